// LDR-FLIP (Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom, Fairchild 2020, "FLIP: A
// Difference Evaluator for Alternating Images", HPG), implemented from the paper.
//
// Our images are linear HDR radiance; FLIP compares what a viewer sees, so both are first
// tonemapped with the project's FIXED preview tonemap, tonemap_channel(x, 0) (exposure 0,
// ACES fit, sRGB curve), giving sRGB values in [0,1]. No per-image exposure search (that
// would be HDR-FLIP): the same linear error always gives the same score.
#pragma once
#include "pipeline/core/image.h"

namespace strandlab {

// Pixels per degree for a 0.7 m wide 3840-pixel monitor seen from 0.7 m (the paper's
// default observer): 0.7 * (3840 / 0.7) * pi / 180 = 67.02.
double flip_default_pixels_per_degree();

struct FlipResult {
    Image map;          // 1 channel, per-pixel FLIP error in [0,1]
    double mean = 0.0;  // mean of map
};

// Linear HDR RGB(A) inputs (alpha ignored), tonemapped as described above. Throws
// strandlab::Error on size mismatch, fewer than 3 channels or non-finite values.
FlipResult compute_flip(const Image& test, const Image& reference, double pixels_per_degree = flip_default_pixels_per_degree());
// The same on images already in sRGB display values ([0,1], clamped).
FlipResult compute_flip_ldr(const Image& test_srgb, const Image& reference_srgb,
                            double pixels_per_degree = flip_default_pixels_per_degree());

// The colour pipeline for two uniform colours (no spatial structure, so filtering and
// features drop out): the remapped Hunt-adjusted HyAB difference. Exposed for tests.
double flip_uniform_color_error(const float srgb_a[3], const float srgb_b[3]);

}  // namespace strandlab
