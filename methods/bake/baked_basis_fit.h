// The bake's per-vertex fit of its ray samples (direction d_i, crossings f_i) onto the bases of
// shaders/methods/baked_basis.h (parameter `basis` of baked-sh, methods/baked_sh.h):
//  - sh: Monte Carlo projection c_k = 4 pi / n sum f_i Y_k(d_i) (the method's original one,
//    same arithmetic), then, with a window, band l scaled by its factor (sh_window_factor);
//  - sg: the continuous L2 fit c = G^-1 b of probes_basis.h, b_i = integral of B_i f estimated
//    from the rays with their mean m as control variate: b_i = m I_i + 4 pi / n sum B_i(d_j)
//    (f_j - m), so a constant is reproduced exactly; G^-1 is analytic and the same for every
//    vertex (methods/sg_gram.h);
//  - zonal: least squares over the samples in x_i = dot(d_i, t), t the vertex's (rest)
//    tangent: minimises sum_i (f_i - sum_l c_l P_l(x_i))^2 (a tiny ridge keeps it solvable for
//    clustered x), so a function of x alone of degree < order is reproduced exactly. The
//    samples' x are not stratified around t (the rays are stratified in z), which a Monte
//    Carlo projection onto P_l would turn into noise.
#pragma once
#include <cstdint>
#include <vector>

#include "methods/baked_sh.h"

namespace strandlab {

// sh_window_factor (the SH windows) is declared in methods/baked_sh_file.h: the GPU re-bake uses it too.

class BakedBasisFit {
public:
    explicit BakedBasisFit(const BakedShSettings& s);
    uint32_t coefficient_count() const { return count_; }
    // Fits one vertex's n samples: d (unit, in the basis's frame; world for zonal), f, and
    // the tangent t (zonal only). Writes coefficient_count() floats to `out`.
    void fit(const glm::vec3* d, const float* f, uint32_t n, const glm::vec3& t, float* out) const;

private:
    BakedShSettings s_;
    uint32_t count_;
    std::vector<double> gram_inverse_;  // sg
};

}  // namespace strandlab
