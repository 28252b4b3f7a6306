#include "methods/reference/transmittance_error.h"

#include <algorithm>
#include <cmath>

#include "pipeline/core/error.h"

namespace strandlab {

TransmittanceError transmittance_error(const std::vector<uint32_t>& method, const std::vector<uint32_t>& exact,
                                       uint32_t vertices, uint32_t stride, const std::vector<bool>& shadow_light) {
    const size_t words = size_t(vertices) * stride;
    if (exact.size() != words)
        fail("transmittance error: the exact table holds {} words, {} vertices x stride {} need {}", exact.size(),
             vertices, stride, words);
    if (!method.empty() && method.size() < words)
        fail("transmittance error: light_visibility holds {} words, {} vertices x stride {} need {}", method.size(),
             vertices, stride, words);
    if (shadow_light.size() > size_t(stride) * 4)
        fail("transmittance error: {} lights do not fit stride {}", shadow_light.size(), stride);
    // Differences live on the 1/255 grid: count them exactly, then read the statistics off.
    std::array<uint64_t, 511> diff{};  // index d + 255, d in [-255, 255]
    for (uint32_t v = 0; v < vertices; ++v)
        for (size_t l = 0; l < shadow_light.size(); ++l) {
            if (!shadow_light[l]) continue;
            const size_t w = size_t(v) * stride + l / 4;
            const int shift = int(8 * (l % 4));
            const int e = int((exact[w] >> shift) & 0xffu);
            const int m = method.empty() ? 255 : int((method[w] >> shift) & 0xffu);
            ++diff[size_t(m - e + 255)];
        }
    TransmittanceError out;
    double abs_sum = 0, signed_sum = 0;
    for (int i = 0; i < 511; ++i) {
        const uint64_t n = diff[size_t(i)];
        if (!n) continue;
        const int d = i - 255;
        out.pairs += n;
        abs_sum += double(n) * std::abs(d);
        signed_sum += double(n) * d;
        // Bin of d / 255 on [-1, 1] in kBins equal bins (d = 255 falls in the last).
        const int bin = std::min(int((double(d) / 255.0 + 1.0) * 0.5 * TransmittanceError::kBins),
                                 TransmittanceError::kBins - 1);
        out.histogram[size_t(bin)] += n;
    }
    if (out.pairs == 0) return out;
    out.mae = abs_sum / 255.0 / double(out.pairs);
    out.bias = signed_sum / 255.0 / double(out.pairs);
    // The smallest |d| with at least 95% of the pairs at or below it.
    const uint64_t need = uint64_t(std::ceil(0.95 * double(out.pairs)));
    uint64_t seen = 0;
    for (int a = 0; a <= 255; ++a) {
        seen += diff[size_t(255 + a)] + (a > 0 ? diff[size_t(255 - a)] : 0);
        if (seen >= need) {
            out.p95 = a / 255.0;
            break;
        }
    }
    return out;
}

}  // namespace strandlab
