// Image-pair error metrics against a reference (DESIGN.md "Metrics"): RMSE, relMSE, SMAPE
// and FLIP (NVIDIA's HDR-FLIP for linear images, LDR-FLIP for sRGB ones; flip.h), per-pixel
// error images and colour-mapped heatmaps.
#pragma once
#include <string>

#include "methods/reference/flip.h"
#include "pipeline/core/image.h"

namespace strandlab {

// What the images given to compute_metrics hold, which decides the FLIP variant: linear
// radiance (renders, EXR/PFM) gets HDR-FLIP, sRGB display values in [0,1] (8-bit PNG / 255)
// get LDR-FLIP.
enum class FlipInput { linear_hdr, srgb_ldr };

struct ImageMetrics {
    double rmse = 0;       // sqrt(mean over pixels and RGB of (x - r)^2)
    double relmse = 0;     // mean of (x - r)^2 / (r^2 + 0.01)
    double smape = 0;      // mean of |x - r| / (|x| + |r|) (0 where both are 0): a fraction in [0,1]
    double flip_mean = 0;  // mean HDR-FLIP (linear inputs) or LDR-FLIP (sRGB inputs), as NVIDIA's tool (flip.h)
    FlipExposureRange flip_exposures;  // HDR-FLIP's exposures, from the reference (count = 0 for LDR-FLIP)
    int width = 0, height = 0;
};

// Over the RGB channels (alpha ignored), on the values as given (for sRGB inputs RMSE, relMSE
// and SMAPE are of the display values). Throws strandlab::Error starting with the name of
// the offending image on a size mismatch, fewer than 3 channels or any NaN/Inf. With
// `with_flip` false FLIP is skipped (flip_mean = -1): at 1080p it costs seconds.
ImageMetrics compute_metrics(const Image& test, const Image& ref, const std::string& test_name = "test",
                             const std::string& ref_name = "reference", FlipInput flip_input = FlipInput::linear_hdr,
                             bool with_flip = true);

// Validates one image for metrics (>= 3 channels, consistent size, all finite).
void check_metric_image(const Image& img, const std::string& name);

// 1-channel image of mean over RGB of (x - r)^2 / (r^2 + 0.01) (sizes must match).
Image per_pixel_relmse(const Image& test, const Image& ref, const std::string& test_name = "test",
                       const std::string& ref_name = "reference");

// Maps a 1-channel error image to display RGB with the magma colormap, error/max clamped to [0,1].
Image make_error_heatmap(const Image& error, float max);

}  // namespace strandlab
