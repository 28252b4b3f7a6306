#version 460
// probes_list: the compacted list of the probes probes_mark raised, in probes_trace's
// indirect dispatch: probe_list_args is (x, y, 1, count), x y groups of PROBES_TRACE_GROUP
// lanes for count probes of pc.lanes lanes each, in rows of at most pc.row_groups groups
// (PROBES_LIST_ROW: hero's 590,000 probes of 8 lanes take 73,728 groups).
// One atomicAdd per subgroup reserves its slots; the list's order varies, its set does not
// (each probe's coefficients depend on its index alone).
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#include "methods/probes_basis.h"
layout(local_size_x = 128) in;

layout(std430, binding = 0) readonly buffer ProbeNeeded { uint probe_needed[]; };
layout(std430, binding = 1) writeonly buffer ProbeList { uint probe_list[]; };
layout(std430, binding = 2) buffer ProbeListArgs { uvec4 probe_list_args; };
layout(push_constant) uniform Push { ProbesListPush pc; };

void main() {
    uint k = gl_GlobalInvocationID.x;
    if (k == 0u) probe_list_args.z = 1u;  // x and y start at 0: an empty list stays a zero-group dispatch
    // No early return: every lane takes part in the subgroup operations below.
    bool needed = k < pc.probe_total && ((probe_needed[k / 32u] >> (k % 32u)) & 1u) != 0u;
    uvec4 ballot = subgroupBallot(needed);
    uint n = subgroupBallotBitCount(ballot);
    if (n == 0u) return;  // uniform
    uint base = 0u;
    if (subgroupElect()) {
        base = atomicAdd(probe_list_args.w, n);
        // Both are non-decreasing in the groups, so the largest reservation's are the maxima.
        uint groups = ((base + n) * pc.lanes + PROBES_TRACE_GROUP - 1u) / PROBES_TRACE_GROUP;
        atomicMax(probe_list_args.x, min(groups, pc.row_groups));
        atomicMax(probe_list_args.y, (groups + pc.row_groups - 1u) / pc.row_groups);
    }
    base = subgroupBroadcastFirst(base);
    if (needed) probe_list[base + subgroupBallotExclusiveBitCount(ballot)] = k;
}
