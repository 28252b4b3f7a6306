#version 460
// baked_rebake_scatter (re-bake grid, methods/baked_sh_rebake_grid.h): every item (segment or
// triangle, baked_rebake_items.glsl) writes its reference into each cell it was counted in,
// at start[cell] + (the cell's count, decremented): cell c lists refs[start[c] .. start[c+1]).
// Nothing is written when the frame's references exceed the capacity (the re-bake then skips
// the frame and says so in the header).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/baked_rebake_grid.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 1) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 2) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 3) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 4) readonly buffer BakedRebakeGrid { RebakeGridGpu grid; };
layout(std430, binding = 5) buffer BakedRebakeCells { uint cells[]; };
layout(std430, binding = 6) writeonly buffer BakedRebakeRefs { uint refs[]; };
layout(push_constant) uniform Push { RebakeItemsPush pc; };

#include "methods/baked_rebake_items.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (grid.refs.x > grid.refs.y) return;
    vec3 bmin, bmax;
    if (!rebake_item_box(i, pc.vertices, pc.triangles, bmin, bmax)) return;
    RebakeLayout l = rebake_layout(grid);
    ivec3 c0, c1;
    rebake_box_cells(l, bmin, bmax, c0, c1);
    uint ref = rebake_item_ref(i, pc.vertices);
    for (int z = c0.z; z <= c1.z; ++z)
        for (int y = c0.y; y <= c1.y; ++y)
            for (int x = c0.x; x <= c1.x; ++x) {
                uint c = rebake_cell_index(l, ivec3(x, y, z));
                uint k = atomicAdd(cells[c], 0xffffffffu);  // -1: the old count is 1.. count
                refs[cells[REBAKE_MAX_CELLS + c] + k - 1u] = ref;
            }
}
