#include "pipeline/core/effect_params.h"

#include <iterator>
#include <map>

#include "pipeline/core/error.h"
#include "pipeline/core/scene.h"

namespace strandlab {

namespace {

struct Section {
    ParamTable params;
    std::vector<std::string> structure;
};

const std::map<std::string, Section>& sections() {
    static const std::map<std::string, Section> s = {
        {"simulation",
         {{integer("substeps", 4, 1, 64, "solver steps per frame"),
           real("damping", 0.9, 0.0, 1.0, "s_damping of the DFTL velocity correction (Mueller et al. 2012)"),
           real("air_drag", 1.0, 0.0, 1000.0, "velocity decay per second (1/s)"),
           vec3("gravity", {0.0, -9.81, 0.0}, -1e4, 1e4, "acceleration (m/s^2)"),
           real("frame_rate", 24.0, 1.0, 1000.0, "frames per second (time step = 1 / frame_rate)"),
           real("collision_margin", 0.002, 0.0, 0.1, "particles are kept this far outside the head SDF (m)"),
           integer("sdf_resolution", 64, 8, 256, "voxels along the longest axis of the head's SDF grid"),
           integer("density_resolution", 64, 0, 256, "voxel density grid the simulation writes (0: none; not 1)"),
           text("sdf_file", "", "a baked dense SDF (`strandlab bake-sdf`), against the scene's folder; empty: build at load"),
           choice("state", "wavefront", {std::begin(kSimStateNames), std::end(kSimStateNames)},
                  "where the substeps keep a strand's state: global memory, workgroup memory, the lane's private "
                  "arrays, or a wavefront of lanes, one substep each, passing it on (the same result; speeds: "
                  "docs/scene-format.md)"),
           integer("wavefront_lanes", 0, 0, 8,
                   "with state wavefront: lanes a strand at most, one substep each (0: as many as the substeps, 8 and "
                   "the subgroup allow); fewer run the substeps in more rounds with fewer warps (the same result)"),
           flag("collision_skip", false,
                "skip the collision test of a vertex that the SDF's value at its prediction and the SDF's Lipschitz "
                "bound prove outside the margin (the same result; that value's fetch does not wait on the chain)"),
           integer("collision_steps", 3, 1, 8,
                   "Newton steps of a collision at most: each samples the SDF where the last left the vertex and, "
                   "inside the margin, pushes it out along the gradient"),
           real("collision_tolerance", 0.05, 0.0, 1.0,
                "a vertex pushed out to within this fraction of the margin of it takes no further Newton step "
                "(0: every step until outside or collision_steps)"),
           flag("sdf_gradient", false,
                "the SDF grid holds each voxel's gradient beside its distance: one sample per collision step "
                "instead of seven (central differences); within one collision margin of them"),
           flag("sdf_image", true,
                "sample the head SDF from a 3D image with the texture unit's trilinear filter (within one collision "
                "margin of the buffer's result)"),
           flag("sdf_half", false,
                "with sdf_image: the image holds 16-bit floats (R16F; RGBA16F with sdf_gradient): half its bytes, "
                "within one collision margin of the 32-bit image's result")},
          {}}},
        {"wind",
         {{real("turbulence", 0.3, 0.0, 10.0, "relative strength of the gusts (smooth noise)"),
           real("frequency", 4.0, 0.0, 1000.0, "spatial frequency of the gusts (1/m)")},
          {"direction", "strength"}}},
        {"lod",
         {{integer("max_strands", 65536, 1, 1 << 24, "quality setting: strands a model keeps at most"),
           integer("min_strands", 1000, 0, 1 << 24, "models with at most this many strands are never reduced"),
           real("tile_budget", 2000.0, 0.0, kUnbounded, "segments per 64x64-pixel tile of a model's screen area (the talk: 2000)",
                true),
           integer("global_cap", 2000000, 1, int64_t(1) << 40, "segments over all models, reduced proportionally (the talk: 2M)"),
           real("skip_distance", 0.0, 0.0, kUnbounded, "models farther than this draw every other vertex (m); 0: never")},
          {}}},
        {"hat",
         {{vec3("half_extents", {0.1, 0.1, 0.1}, 0.0, kUnbounded, "half sizes of the exclusion box (> 0, required)"),
           vec3("rotate_deg", {0.0, 0.0, 0.0}, -kUnbounded, kUnbounded, "box orientation, XYZ Euler like transforms"),
           vec3("sphere_offset", {0.0, 0.0, 0.0}, -kUnbounded, kUnbounded, "preserving sphere's centre relative to the box centre"),
           real("sphere_radius", 0.0, 0.0, kUnbounded, "preserving sphere's radius (0: none)")},
          {"center", "worn"}}},
        {"motion_vectors",
         {{flag("full_precision", false, "false: the talk's 2 x 16-bit vertex cache; true: 2 x float32")}, {}}},
        {"shadow_maps",
         {{integer("resolution", 1024, 16, 8192, "texels per side of each map"),
           integer("pcf_radius", 1, 0, 4, "(2r+1)^2 nearest-texel taps"),
           real("normal_offset", 1.5, 0.0, 16.0, "receiver offset along its normal, in texels (against acne)"),
           choice("hair", "proxy", {"proxy", "none"}, "proxy: grooms cast through their proxies; none: meshes only"),
           real("proxy_voxel", 0.01, 0.0, kUnbounded, "voxel edge of the generated proxies (scene units)", true),
           integer("proxy_dilate", 1, 0, 8, "voxels the strands' envelope is grown by")},
          {"proxies"}}},
        {"skin_shadows",
         {{integer("steps", 32, 1, 1024, "samples per grid crossed towards a light (and for SO)"),
           integer("ao_directions", 8, 0, 64, "cosine-distributed AO directions (0: no AO)"),
           integer("ao_steps", 8, 1, 256, "samples per AO direction"),
           real("ao_distance", 0.05, 0.0, kUnbounded, "AO ray length (scene units)", true),
           real("start_offset", 1.0, 0.0, kUnbounded, "voxels skipped off the surface (the roots' own deposit)"),
           integer("grid_resolution", 128, 2, 256,
                   "voxels along the longest axis of its own density grid, when neither the method nor the "
                   "simulation builds one")},
          {}}},
        {"composition",
         {{real("hair_bias", 0.5, -kUnbounded, kUnbounded, "metres added to every hair model's sort distance (the talk: 0.5)"),
           flag("facial_first", true, "facial hair before the head hair of the same character"),
           real("hair_depth_alpha", 0.5, 0.0, 1.0, "hair writes its depth where its alpha reaches this", true)},
          {}}},
    };
    return s;
}

const Section& section(const std::string& name) {
    auto it = sections().find(name);
    if (it == sections().end()) fail("no scene section '{}' has a parameter table", name);
    return it->second;
}

}  // namespace

const ParamTable& section_params(const std::string& name) { return section(name).params; }
const std::vector<std::string>& section_structure_keys(const std::string& name) { return section(name).structure; }

std::vector<std::string> section_names() {
    std::vector<std::string> out;
    for (auto& [name, s] : sections()) out.push_back(name);
    return out;
}

}  // namespace strandlab
