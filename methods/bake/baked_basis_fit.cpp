#include "methods/bake/baked_basis_fit.h"

#include <cmath>

#include "methods/bake/baked_sh_bake.h"
#include "methods/sg_gram.h"
#include "pipeline/core/error.h"

namespace strandlab {

using namespace shader;

BakedBasisFit::BakedBasisFit(const BakedShSettings& s)
    : s_(s), count_(baked_coeff_count(s.basis, s.basis == BAKED_BASIS_SG ? s.lobes : s.order)) {
    if (s.basis == BAKED_BASIS_SG) gram_inverse_ = sg_gram_inverse(s.lobes, s.sharpness, "method 'baked-sh'");
}

void BakedBasisFit::fit(const glm::vec3* d, const float* f, uint32_t n, const glm::vec3& t, float* out) const {
    for (uint32_t k = 0; k < count_; ++k) out[k] = 0.f;
    if (n == 0) return;
    if (s_.basis == BAKED_BASIS_SH) {
        const float weight = float(4.0 * M_PI / n);
        for (uint32_t i = 0; i < n; ++i) sh_accumulate(s_.order, d[i], f[i], weight, out);
        if (s_.window != BAKED_WINDOW_NONE)
            for (uint32_t k = 0; k < count_; ++k)
                out[k] *= sh_window_factor(s_.window, s_.order, uint32_t(std::sqrt(double(k)) + 1e-9));
        return;
    }
    if (s_.basis == BAKED_BASIS_SG) {
        double S[BAKED_MAX_COEFFS] = {}, Q[BAKED_MAX_COEFFS] = {}, M = 0;
        for (uint32_t i = 0; i < n; ++i) {
            S[0] += f[i], Q[0] += 1.0;
            for (uint32_t k = 0; k < s_.lobes; ++k) {
                const double g = baked_sg_lobe(k, s_.lobes, s_.sharpness, d[i]);
                S[k + 1] += g * f[i], Q[k + 1] += g;
            }
            M += f[i];
        }
        const double m = M / n, w = 4.0 * M_PI / n;
        double b[BAKED_MAX_COEFFS];
        for (uint32_t k = 0; k < count_; ++k)
            b[k] = m * probes_basis_integral(PROBES_SG, s_.sharpness, k) + w * (S[k] - m * Q[k]);
        for (uint32_t r = 0; r < count_; ++r) {
            double c = 0;
            for (uint32_t k = 0; k < count_; ++k) c += gram_inverse_[size_t(r) * count_ + k] * b[k];
            out[r] = float(c);
        }
        return;
    }
    // Zonal: normal equations (A^T A + ridge) c = A^T f, A_il = P_l(x_i), by Cholesky.
    const uint32_t N = count_;
    double A[BAKED_ZONAL_MAX_ORDER][BAKED_ZONAL_MAX_ORDER] = {}, r[BAKED_ZONAL_MAX_ORDER] = {};
    for (uint32_t i = 0; i < n; ++i) {
        float p[BAKED_ZONAL_MAX_ORDER];
        baked_legendre(N, glm::dot(d[i], t), p);
        for (uint32_t a = 0; a < N; ++a) {
            r[a] += double(p[a]) * f[i];
            for (uint32_t b = 0; b < N; ++b) A[a][b] += double(p[a]) * p[b];
        }
    }
    double trace = 0;
    for (uint32_t a = 0; a < N; ++a) trace += A[a][a];
    for (uint32_t a = 0; a < N; ++a) A[a][a] += 1e-9 * trace / N + 1e-30;
    double L[BAKED_ZONAL_MAX_ORDER][BAKED_ZONAL_MAX_ORDER] = {};
    for (uint32_t a = 0; a < N; ++a)
        for (uint32_t b = 0; b <= a; ++b) {
            double v = A[a][b];
            for (uint32_t k = 0; k < b; ++k) v -= L[a][k] * L[b][k];
            L[a][b] = a == b ? std::sqrt(std::max(v, 1e-300)) : v / L[b][b];
        }
    double y[BAKED_ZONAL_MAX_ORDER];
    for (uint32_t a = 0; a < N; ++a) {
        double v = r[a];
        for (uint32_t k = 0; k < a; ++k) v -= L[a][k] * y[k];
        y[a] = v / L[a][a];
    }
    double c[BAKED_ZONAL_MAX_ORDER];
    for (uint32_t a = N; a-- > 0;) {
        double v = y[a];
        for (uint32_t k = a + 1; k < N; ++k) v -= L[k][a] * c[k];
        c[a] = v / L[a][a];
    }
    for (uint32_t a = 0; a < N; ++a) out[a] = float(c[a]);
}

}  // namespace strandlab
