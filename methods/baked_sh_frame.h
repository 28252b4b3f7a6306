// The local frames of baked-sh (parameter `frame`, docs/methods.md): the bake stores each
// vertex's crossing function in a frame that moves with its strand, and the lookup turns the
// light direction into the vertex's current frame, so skinned and simulated hair carries its
// baked shadows along. The frame arithmetic is shaders/methods/strand_frame.h (shared with the
// GPU pass baked_sh_frames); this file gathers what it needs from a scene on the CPU: the
// per-strand table, the rest frames the bake projects in, and a CPU twin of the current frames.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "methods/strand_frame.h"
#include "pipeline/core/assets.h"
#include "pipeline/core/scene.h"
#include "pipeline/core/skin_binding.h"

namespace strandlab {

// World: world-space directions. Strand: the root frame, transported along the strand under
// simulation. Root: the root frame alone (a strand's vertices all turn with its skinned root,
// not with the strand's own bending under simulation; the world frame without skinning).
enum class BakedShFrame { World, Strand, Root };

// "world" | "strand" | "root"; anything else is an error naming the parameter.
BakedShFrame parse_baked_sh_frame(const std::string& name);
const char* baked_sh_frame_name(BakedShFrame f);

// The FRAME_* flags `frame` means for `scene`: world is 0; strand takes the root frame from
// the skinning (FRAME_ROOT_SKIN) when the scene skins, and transports it along the strand
// (FRAME_TRANSPORT) when it simulates (simulation or wind); root only the former. A static
// scene's strand and root frames are the identity, so its bake and lookup are the world
// ones, bit for bit.
uint32_t baked_sh_frame_flags(const Scene& scene, BakedShFrame frame);
// "world", "strand (root)", "strand (transport)", "strand (root + transport)".
std::string baked_sh_frame_description(uint32_t flags);

struct StrandFrameTable {
    uint32_t flags = 0;
    std::vector<shader::StrandFrameGpu> strands;  // global strand order (grooms in scene order)
    std::vector<glm::vec4> root_rest;             // per strand: rest root frame (identity without FRAME_ROOT_SKIN)
    // FRAME_ROOT_SKIN only: per strand its root binding (bind_groom, as the skinning binds it)
    // and the index of the mesh it is bound to.
    std::vector<RootBinding> roots;
    std::vector<uint32_t> root_mesh;
};

// The table for `flags` (roots bound to their attach_to mesh as the skinning binds them).
// Errors name the scene file (a groom without attach_to under FRAME_ROOT_SKIN).
StrandFrameTable strand_frame_table(const Scene& scene, const SceneAssets& assets, uint32_t flags);

// Per global vertex, the frame (quaternion) for the given per-strand root frames and vertex
// positions (global vertex order): the rest frames with table.root_rest and the assets'
// positions; the current ones with the current root frames and positions (CPU twin of the
// baked_sh_frames pass).
std::vector<glm::vec4> strand_vertex_frames(const StrandFrameTable& table, const std::vector<glm::vec4>& roots,
                                            const std::vector<glm::vec3>& positions);
std::vector<glm::vec4> strand_rest_frames(const StrandFrameTable& table, const SceneAssets& assets);

// The current root frames of a skinned scene on the CPU (root_frame of skin_binding.h) for the
// meshes' current positions (per mesh, scene order); identity without FRAME_ROOT_SKIN.
std::vector<glm::vec4> strand_current_roots(const StrandFrameTable& table, const SceneAssets& assets,
                                            const std::vector<std::vector<glm::vec3>>& mesh_positions);

}  // namespace strandlab
