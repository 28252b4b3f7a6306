#version 460
// deep-opacity, dom_accumulate (second dispatch): per texel, the layers' fixed-point
// crossings become cumulative crossings (floats, in place): layer k then holds the
// crossings in front of the end of layer k, the deep opacity of the paper.
#extension GL_GOOGLE_include_directive : require
#include "shared/common.glsl"
#include "methods/deep_opacity_common.glsl"
layout(local_size_x = 64) in;

layout(std430, binding = 0) buffer DomLayers { uint dom_layers[]; };

void main() {
    uint texel = DOM_ITEM;  // over all maps
    if (texel >= pc.dims.w) return;
    uint layers = pc.dims.y;
    float sum = 0.0;
    for (uint k = 0u; k < layers; ++k) {
        uint i = texel * layers + k;
        sum += float(dom_layers[i]) / DOM_CROSSING_SCALE;
        dom_layers[i] = floatBitsToUint(sum);
    }
}
