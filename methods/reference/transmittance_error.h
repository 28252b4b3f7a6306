// The error of visibility itself (DESIGN.md, "Metrics"): per vertex and shadow-casting
// light, the 8-bit transmittance a method wrote to light_visibility against the exact
// one. Both sides are packed as the shade pass reads them (pack_visibility: light l in
// byte l % 4 of uint l / 4), so the comparison sees exactly what shading sees.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace strandlab {

struct TransmittanceError {
    static constexpr int kBins = 40;  // signed-error histogram over [-1, 1]
    double mae = 0;                   // mean |method - exact|
    double p95 = 0;                   // 95th percentile of |method - exact| (exact on the 1/255 grid)
    double bias = 0;                  // mean signed: negative = too dark, positive = leaking
    uint64_t pairs = 0;               // (vertex, shadow-casting light) pairs compared
    std::array<uint64_t, kBins> histogram{};
};

// `method` and `exact` hold `stride` uints per vertex for `vertices` vertices; `method`
// empty means every light fully visible (a method without visibility). Only lights with
// shadow_light[l] set are compared. Throws on a size mismatch.
TransmittanceError transmittance_error(const std::vector<uint32_t>& method, const std::vector<uint32_t>& exact,
                                       uint32_t vertices, uint32_t stride, const std::vector<bool>& shadow_light);

}  // namespace strandlab
