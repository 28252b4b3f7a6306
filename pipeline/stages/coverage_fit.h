// Additive coverage -> alpha (the talk, "Composition"): strands in one pixel are assumed to
// have similar screen thickness, so the union coverage of many random opaque lines is a
// function of the sum of their individual coverages. We simulate that numerically and fit
// polynomials (quadratic, as shipped, and 5th degree). The build runs this to generate
// coverage_fit.h, which the compose shader and the CPU compositor include.
#pragma once
#include <cstdint>
#include <vector>

namespace strandlab {

struct CoverageSamples {
    std::vector<double> additive;  // sum of the coverages of the lines drawn so far
    std::vector<double> total;     // exact coverage of their union
};

struct CoverageSimOptions {
    int trials = 400;           // independent pixels
    int lines = 48;             // lines drawn per pixel
    double width_px = 0.22;     // a typical strand covers ~20-25% of a pixel (the talk)
    int grid = 128;             // sub-samples per pixel side
    uint64_t seed = 7;
};

CoverageSamples simulate_random_lines(const CoverageSimOptions& o);

struct CoverageFit {
    int degree = 2;
    std::vector<double> coeffs;  // c[1..degree] of sum c_k x^k (c[0] = 0: no coverage, no alpha)
    double x_max = 0;            // inputs are clamped to [0, x_max] (the fit's monotone range)
    double rms_error = 0, max_error = 0;  // against the simulated union coverage
    double eval(double x) const;
};

// Least squares fit of degree `degree` through the origin over additive coverage in
// [0, x_fit]; x_max is where the polynomial stops increasing (or x_fit).
CoverageFit fit_coverage(const CoverageSamples& s, int degree, double x_fit = 3.0);

}  // namespace strandlab
