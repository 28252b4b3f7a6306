// FLIP image difference, as NVIDIA's reference implementation computes it (NVlabs/flip,
// FLIP v1.6, C++ tool, default settings). Written from the papers and from reading that
// code, not copied from it:
//   LDR-FLIP: Andersson, Nilsson, Akenine-Moller, Oskarsson, Astrom, Fairchild 2020, "FLIP: A
//             Difference Evaluator for Alternating Images", HPG.
//   HDR-FLIP: Andersson, Nilsson, Shirley, Akenine-Moller 2021, "Visualizing Errors in
//             Rendered High Dynamic Range Images", Eurographics.
//
// compute_flip takes our linear HDR radiance and returns HDR-FLIP: an exposure range is
// derived from the REFERENCE's luminance (start exposure maps its maximum, stop exposure its
// median, to 0.85 after the ACES tone mapper), both images are exposed, ACES-tonemapped and
// clamped at max(2, ceil(stop - start)) evenly spaced exposures, LDR-FLIP is evaluated on
// each pair, and the per-pixel error is the maximum over the exposures.
// compute_flip_ldr takes 8-bit-style sRGB display values and returns LDR-FLIP.
// tests/reference/test_flip.cpp holds both to NVIDIA's numbers and per-pixel maps for three
// render pairs of this project (tests/data/flip/).
#pragma once
#include "pipeline/core/image.h"

namespace strandlab {

// Pixels per degree for a 0.7 m wide 3840-pixel monitor seen from 0.7 m (the paper's
// default observer): 0.7 * (3840 / 0.7) * pi / 180 = 67.02.
double flip_default_pixels_per_degree();

// HDR-FLIP's exposures, in stops (the images are multiplied by 2^exposure before tone mapping).
struct FlipExposureRange {
    double start = 0.0, stop = 0.0;
    int count = 0;  // number of exposures, evenly spaced from start to stop inclusive
};

struct FlipResult {
    Image map;                    // 1 channel, per-pixel FLIP error in [0,1]
    double mean = 0.0;            // mean of map
    FlipExposureRange exposures;  // HDR-FLIP only (count = 0 for LDR-FLIP)
};

// HDR-FLIP on linear HDR RGB(A) inputs (alpha ignored), exposure range from the reference as
// flip_exposure_range() computes it. Throws strandlab::Error on size mismatch, fewer than 3
// channels or non-finite values.
FlipResult compute_flip(const Image& test, const Image& reference, double pixels_per_degree = flip_default_pixels_per_degree());
// LDR-FLIP on images in sRGB display values (e.g. 8-bit PNG / 255; clamped to [0,1]).
FlipResult compute_flip_ldr(const Image& test_srgb, const Image& reference_srgb,
                            double pixels_per_degree = flip_default_pixels_per_degree());

// The exposure range HDR-FLIP uses for a linear reference (HDR-FLIP paper, Sec. 4; the FLIP
// tool's automatic range): with luminance Y = 0.2126 R + 0.7152 G + 0.0722 B and x85 the
// input for which the ACES tone mapper gives 0.85, start = log2(x85 / max Y), stop =
// log2(x85 / median Y) (median = element n/2 of the sorted luminances), count = max(2,
// ceil(stop - start)). Where NVIDIA's tool has no finite answer (median luminance <= 0, e.g.
// a mostly black background) the median of the positive luminances is used instead, and an
// all-black reference gives start = stop = 0.
FlipExposureRange flip_exposure_range(const Image& reference);

// The colour pipeline for two uniform colours given in sRGB (no spatial structure, so
// filtering and features drop out): the remapped Hunt-adjusted HyAB difference. For tests.
double flip_uniform_color_error(const float srgb_a[3], const float srgb_b[3]);

}  // namespace strandlab
