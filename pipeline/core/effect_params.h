// The parameter tables of the scene's effect sections (SCENE.md: `simulation`, `wind`, `lod`,
// `hat`, `motion_vectors`, `shadow_maps`, `skin_shadows`) and of `composition`: the scalar and vector keys,
// each described once (pipeline/core/params.h). The scene parser validates those keys with
// them, the effects list them (`strandlab effects`), and `--set SECTION.KEY=VALUE` sets them.
// Keys that are structures (animated tracks, lists of proxies) are parsed by the scene
// parser itself; section_structure_keys() names them.
#pragma once
#include <string>
#include <vector>

#include "pipeline/core/params.h"

namespace strandlab {

// The table of a section ("simulation", "wind", "lod", "hat", "motion_vectors",
// "shadow_maps", "skin_shadows", "composition"); throws for an unknown section name.
const ParamTable& section_params(const std::string& section);
// The section's keys that are not in its table (parsed as structures).
const std::vector<std::string>& section_structure_keys(const std::string& section);
std::vector<std::string> section_names();

}  // namespace strandlab
