#include "pipeline/stages/coverage_fit.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace strandlab {

CoverageSamples simulate_random_lines(const CoverageSimOptions& o) {
    CoverageSamples out;
    std::mt19937_64 rng(o.seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const int n = o.grid;
    std::vector<uint8_t> covered(size_t(n) * n);
    for (int t = 0; t < o.trials; ++t) {
        std::fill(covered.begin(), covered.end(), 0);
        double additive = 0;
        size_t union_count = 0;
        for (int l = 0; l < o.lines; ++l) {
            // A line through a uniform point of the pixel with a uniform direction.
            double px = u(rng), py = u(rng), a = u(rng) * M_PI;
            double nx = -std::sin(a), ny = std::cos(a);
            size_t mine = 0;
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    double sx = (i + 0.5) / n - px, sy = (j + 0.5) / n - py;
                    if (std::abs(sx * nx + sy * ny) < 0.5 * o.width_px) {
                        ++mine;
                        uint8_t& c = covered[size_t(j) * n + i];
                        if (!c) { c = 1; ++union_count; }
                    }
                }
            additive += double(mine) / (double(n) * n);
            out.additive.push_back(additive);
            out.total.push_back(double(union_count) / (double(n) * n));
        }
    }
    return out;
}

double CoverageFit::eval(double x) const {
    x = std::clamp(x, 0.0, x_max);
    double y = 0, p = x;
    for (double c : coeffs) { y += c * p; p *= x; }
    return std::clamp(y, 0.0, 1.0);
}

// Solves the normal equations with Gaussian elimination (the system is tiny).
static std::vector<double> solve(std::vector<std::vector<double>> a, std::vector<double> b) {
    const size_t n = b.size();
    for (size_t c = 0; c < n; ++c) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; ++r)
            if (std::abs(a[r][c]) > std::abs(a[piv][c])) piv = r;
        std::swap(a[c], a[piv]);
        std::swap(b[c], b[piv]);
        for (size_t r = c + 1; r < n; ++r) {
            double f = a[r][c] / a[c][c];
            for (size_t k = c; k < n; ++k) a[r][k] -= f * a[c][k];
            b[r] -= f * b[c];
        }
    }
    std::vector<double> x(n);
    for (size_t i = n; i-- > 0;) {
        double s = b[i];
        for (size_t k = i + 1; k < n; ++k) s -= a[i][k] * x[k];
        x[i] = s / a[i][i];
    }
    return x;
}

CoverageFit fit_coverage(const CoverageSamples& s, int degree, double x_fit) {
    CoverageFit f;
    f.degree = degree;
    const size_t d = size_t(degree);
    std::vector<std::vector<double>> ata(d, std::vector<double>(d, 0.0));
    std::vector<double> atb(d, 0.0);
    for (size_t i = 0; i < s.additive.size(); ++i) {
        double x = s.additive[i];
        if (x > x_fit) continue;
        std::vector<double> row(d);
        double p = x;
        for (size_t k = 0; k < d; ++k) { row[k] = p; p *= x; }
        for (size_t r = 0; r < d; ++r) {
            for (size_t c = 0; c < d; ++c) ata[r][c] += row[r] * row[c];
            atb[r] += row[r] * s.total[i];
        }
    }
    f.coeffs = solve(ata, atb);
    // The monotone range: the first point where the polynomial stops increasing.
    f.x_max = x_fit;
    double prev = 0;
    for (int i = 1; i <= 3000; ++i) {
        double x = x_fit * i / 3000.0, y = 0, p = x;
        for (double c : f.coeffs) { y += c * p; p *= x; }
        if (y < prev) { f.x_max = x_fit * (i - 1) / 3000.0; break; }
        prev = y;
    }
    double se = 0;
    size_t n = 0;
    for (size_t i = 0; i < s.additive.size(); ++i) {
        double e = f.eval(s.additive[i]) - s.total[i];
        se += e * e;
        ++n;
        f.max_error = std::max(f.max_error, std::abs(e));
    }
    f.rms_error = n ? std::sqrt(se / double(n)) : 0;
    return f;
}

}  // namespace strandlab
