#version 460
// baked_rebake_scan (re-bake grid, methods/baked_sh_rebake_grid.h): the exclusive prefix sum
// of the per-cell counts into `start`, over all REBAKE_MAX_CELLS cells (cells outside this
// frame's grid count 0), in three dispatches of REBAKE_SCAN_BLOCK-cell blocks:
//  phase 0: each workgroup sums its block into blocks[b];
//  phase 1: one workgroup scans the block sums (exclusive, in place);
//  phase 2: each workgroup scans its block from its offset into start[], and the last
//           thread writes start[REBAKE_MAX_CELLS] = the total.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/baked_rebake.h"
layout(local_size_x = 256) in;

layout(std430, binding = 0) buffer BakedRebakeCells { uint cells[]; };  // count[MAX_CELLS], start[MAX_CELLS + 1], blocks[SCAN_BLOCKS]
layout(push_constant) uniform Push { RebakeScanPush pc; };

const uint START = REBAKE_MAX_CELLS;
const uint BLOCKS = 2u * REBAKE_MAX_CELLS + 1u;

shared uint s_sum[256];

// Exclusive scan of s_sum (Hillis-Steele on the inclusive sums, then shifted); returns the
// workgroup's total.
uint scan_shared(uint lid, uint value) {
    s_sum[lid] = value;
    barrier();
    for (uint d = 1u; d < 256u; d <<= 1u) {
        uint add = lid >= d ? s_sum[lid - d] : 0u;
        barrier();
        s_sum[lid] += add;
        barrier();
    }
    uint total = s_sum[255];
    uint exclusive = s_sum[lid] - value;
    barrier();
    s_sum[lid] = exclusive;
    barrier();
    return total;
}

void main() {
    uint lid = gl_LocalInvocationID.x, b = gl_WorkGroupID.x;
    if (pc.phase == 1u) {
        uint v = lid < REBAKE_SCAN_BLOCKS ? cells[BLOCKS + lid] : 0u;
        scan_shared(lid, v);
        if (lid < REBAKE_SCAN_BLOCKS) cells[BLOCKS + lid] = s_sum[lid];
        return;
    }
    uint first = b * REBAKE_SCAN_BLOCK + 4u * lid;
    uvec4 c = uvec4(cells[first], cells[first + 1u], cells[first + 2u], cells[first + 3u]);
    uint mine = c.x + c.y + c.z + c.w;
    uint total = scan_shared(lid, mine);
    if (pc.phase == 0u) {
        if (lid == 0u) cells[BLOCKS + b] = total;
        return;
    }
    uint at = cells[BLOCKS + b] + s_sum[lid];
    cells[START + first] = at;
    cells[START + first + 1u] = at + c.x;
    cells[START + first + 2u] = at + c.x + c.y;
    cells[START + first + 3u] = at + c.x + c.y + c.z;
    if (b == REBAKE_SCAN_BLOCKS - 1u && lid == 255u) cells[START + REBAKE_MAX_CELLS] = at + mine;
}
