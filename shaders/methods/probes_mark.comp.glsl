#version 460
// probes_mark: over the vertex list, raises the bit of each probe a listed vertex looks up
// (methods/probes_pair.glsl, as probes_lookup reads them), so that the trace runs on those
// alone (issue 9 item 2: culled hair costs nothing there either). Bits are set with atomicOr
// (32 probes a word); the pass clears them first.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
#define VERTEX_LIST_BINDING 4
#include "shared/vertex_list.glsl"
layout(local_size_x = VERTEX_LIST_GROUP) in;  // over the vertex list

layout(std430, binding = 0) readonly buffer Models { ModelGpu models[]; };
layout(std430, binding = 1) readonly buffer ProbeVertex { uint probe_vertex[]; };
layout(std430, binding = 2) readonly buffer VertexProbe { uint vertex_probe[]; };
layout(std430, binding = 3) buffer ProbeNeeded { uint probe_needed[]; };
layout(push_constant) uniform Push { ProbesLookupPush pc; };
#include "methods/probes_pair.glsl"

void main() {
    ModelGpu m = models[pc.model];
    uint i;
    if (!listed_vertex(pc.model, m.render.x, i)) return;
    uint k, k1;
    probes_pair(m.vertices.x + i, pc.probe_total, k, k1);
    atomicOr(probe_needed[k / 32u], 1u << (k % 32u));
    if (k1 != k) atomicOr(probe_needed[k1 / 32u], 1u << (k1 % 32u));
}
