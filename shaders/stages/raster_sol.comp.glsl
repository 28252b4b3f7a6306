#version 460
// raster_sol: the rasterizer's speed of light for the benchmark: the same atomic writes to
// the same atlas addresses as a captured raster run (coverage add, early-reject load,
// layer insertion), in the captured order, without any geometry.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "shared/push_constants.h"
layout(local_size_x = 64) in;

layout(std430, binding = 0) readonly buffer RasterCapture { uvec4 capture_header; uvec2 capture[]; };
layout(std430, binding = 1) buffer Atlas { uint atlas[]; };
layout(push_constant) uniform Push { RasterSolPush pc; };

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    uint p = capture[i].x, payload = capture[i].y;
    atomicAdd(atlas[3u * pc.atlas_pixels + p], 1u);
    if (payload >= atlas[2u * pc.atlas_pixels + p]) return;
    for (uint layer = 0u; layer < ATLAS_LAYERS; ++layer) {
        uint old = atomicMin(atlas[layer * pc.atlas_pixels + p], payload);
        if (old == PAYLOAD_EMPTY) break;
        payload = max(old, payload);
    }
}
