#version 460
// sort_scan: the counting sort's exclusive prefix sum over a model's screen buckets
// (one workgroup per model): bucket b's segments go to [cursor[b], cursor[b] + count[b]).
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
layout(local_size_x = 256) in;

layout(std430, binding = 0) readonly buffer Frame { FrameGpu frame; };
layout(std430, binding = 1) readonly buffer SortHist { uint sort_hist[]; };
layout(std430, binding = 2) writeonly buffer SortCursor { uint sort_cursor[]; };

shared uint s_sum[256];

void main() {
    uint m = gl_WorkGroupID.x, i = gl_LocalInvocationID.x, buckets = frame.cull.z;
    uint chunk = (buckets + 255u) / 256u, b0 = min(i * chunk, buckets), b1 = min(b0 + chunk, buckets);
    uint base = m * buckets, sum = 0u;
    for (uint b = b0; b < b1; ++b) sum += sort_hist[base + b];
    s_sum[i] = sum;
    // Hillis-Steele inclusive scan of the 256 chunk sums.
    for (uint d = 1u; d < 256u; d <<= 1) {
        barrier();
        uint add = i >= d ? s_sum[i - d] : 0u;
        barrier();
        s_sum[i] += add;
    }
    barrier();
    uint run = s_sum[i] - sum;  // exclusive
    for (uint b = b0; b < b1; ++b) {
        sort_cursor[base + b] = run;
        run += sort_hist[base + b];
    }
}
