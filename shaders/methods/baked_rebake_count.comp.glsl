#version 460
// baked_rebake_count (re-bake grid, methods/baked_sh_rebake_grid.h): per hair segment (vertex
// with a next one) and per mesh triangle, the cells its box overlaps each get one more
// reference (atomicAdd on `count`); the frame's total goes to the header. Items: every
// vertex (those without a next vertex add nothing), then every triangle.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/baked_rebake_grid.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer Positions { vec4 positions[]; };
layout(std430, binding = 1) readonly buffer VertexFlags { uint vertex_flags[]; };
layout(std430, binding = 2) readonly buffer MeshPositions { vec4 mesh_positions[]; };
layout(std430, binding = 3) readonly buffer MeshIndices { uint mesh_indices[]; };
layout(std430, binding = 4) buffer BakedRebakeGrid { RebakeGridGpu grid; };
layout(std430, binding = 5) buffer BakedRebakeCells { uint cells[]; };  // count[REBAKE_MAX_CELLS], start[.. + 1], blocks
layout(push_constant) uniform Push { RebakeItemsPush pc; };

#include "methods/baked_rebake_items.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    vec3 bmin, bmax;
    if (!rebake_item_box(i, pc.vertices, pc.triangles, bmin, bmax)) return;
    RebakeLayout l = rebake_layout(grid);
    ivec3 c0, c1;
    rebake_box_cells(l, bmin, bmax, c0, c1);
    for (int z = c0.z; z <= c1.z; ++z)
        for (int y = c0.y; y <= c1.y; ++y)
            for (int x = c0.x; x <= c1.x; ++x) atomicAdd(cells[rebake_cell_index(l, ivec3(x, y, z))], 1u);
    uint n = uint((c1.x - c0.x + 1) * (c1.y - c0.y + 1) * (c1.z - c0.z + 1));
    atomicAdd(grid.refs.x, n);
}
