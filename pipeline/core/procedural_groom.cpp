// Procedural grooms on the procedural head's scalp. Each strand is grown as a dense
// centreline (out along the scalp normal and a combed direction, bent by a gravity-like
// curvature, kept outside the skull and neck), then displaced (waves, curls), and finally
// resampled into `segments` chords of exactly equal length summing to the strand length.
#include <algorithm>
#include <cmath>
#include <thread>

#include "pipeline/core/error.h"
#include "pipeline/core/procedural.h"
#include "pipeline/core/rng.h"

namespace strandlab {
namespace {

using Rng = SplitMix64;

constexpr float kPi = 3.14159265358979f;

struct Style {
    float lift;        // weight of the scalp normal in the initial direction (rest: combed)
    float bend_len;    // gravity bends the direction by ds / bend_len per step
    float margin_lo, margin_hi;  // centreline clearance above the skull (metres)
    float amplitude;   // wave amplitude or curl radius (metres)
    float wavelength;  // wave length or curl pitch (metres)
    bool curl;         // helix (curly) instead of a planar wave
};

Style style_of(const std::string& name) {
    if (name == "straight") return {0.2f, 0.035f, 0.002f, 0.008f, 0.f, 1.f, false};
    if (name == "wavy") return {0.2f, 0.035f, 0.003f, 0.009f, 0.004f, 0.045f, false};
    if (name == "curly") return {0.35f, 0.045f, 0.005f, 0.012f, 0.004f, 0.014f, true};
    if (name == "fur") return {0.85f, 0.4f, 0.001f, 0.002f, 0.f, 1.f, false};
    fail("procedural groom: unknown style '{}' (known: straight, wavy, curly, fur)", name);
}

// Normalized ellipsoid "radius": 1 on the skull surface, < 1 inside.
float skull_f(const glm::vec3& p, const glm::vec3& r) { return glm::length(p / r); }

// Pushes p out of the skull (to f >= 1 + margin/|r|, radially in ellipsoid space) and out of
// the neck cylinder below it.
glm::vec3 push_out(glm::vec3 p, const HeadShape& h, float margin) {
    float f = skull_f(p, h.radii);
    // p / f is the radial projection onto the skull; its length is the local radius.
    float len = glm::length(p);
    float need = len > 1e-9f ? 1.f + margin * f / len : 1.f;
    if (f < need && f > 1e-6f) p *= need / f;
    if (p.y < 0.f && p.y > -h.radii.y - h.neck_length - 0.02f) {
        float rxz = std::sqrt(p.x * p.x + p.z * p.z);
        float need_r = h.neck_radius + margin;
        if (rxz < need_r) {
            if (rxz < 1e-6f) return glm::vec3(need_r, p.y, 0.f);
            p.x *= need_r / rxz;
            p.z *= need_r / rxz;
        }
    }
    return p;
}

// Root region: the upper and back part of the skull. In unit-sphere coordinates the hairline
// is a plane tilted from y = 0.2 at the forehead (+Z) down to y = -0.5 at the nape.
bool on_scalp(const glm::vec3& u) { return u.y > -0.15f + 0.35f * u.z; }

glm::vec3 any_perpendicular(const glm::vec3& t) {
    glm::vec3 a = std::abs(t.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    return glm::normalize(glm::cross(t, a));
}

// Walks along the dense polyline q and returns `segments` + 1 points whose consecutive
// distances are exactly `step`; past the end it continues straight.
void resample_chords(const std::vector<glm::vec3>& q, float step, uint32_t segments, glm::vec3* out) {
    glm::vec3 cur = q[0];
    out[0] = cur;
    size_t k = 0;  // cur lies on segment [q[k], q[k+1]]
    for (uint32_t i = 1; i <= segments; ++i) {
        bool found = false;
        for (; k + 1 < q.size(); ++k) {
            glm::vec3 a = q[k], b = q[k + 1];
            if (glm::length(b - cur) < step) continue;
            // |a + t (b - a) - cur| = step with |a - cur| < step: the larger root lies in [0, 1].
            glm::vec3 e = b - a, w = a - cur;
            float A = glm::dot(e, e), B = 2.f * glm::dot(e, w), C = glm::dot(w, w) - step * step;
            float t = (-B + std::sqrt(std::max(0.f, B * B - 4.f * A * C))) / (2.f * A);
            cur = a + std::clamp(t, 0.f, 1.f) * e;
            found = true;
            break;
        }
        if (!found) {
            glm::vec3 dir = q.back() - q[q.size() - 2];
            dir = glm::length(dir) > 1e-12f ? glm::normalize(dir) : glm::vec3(0, -1, 0);
            cur = cur + dir * step;
            k = q.size() - 1;
        }
        out[i] = cur;
    }
}

void grow_strand(const ProceduralGroom& p, const Style& st, const HeadShape& h, const glm::vec3& u, uint64_t seed,
                 std::vector<glm::vec3>& centre, std::vector<glm::vec3>& dense, glm::vec3* out) {
    Rng rng(seed);
    const glm::vec3 r = h.radii;
    const glm::vec3 root = r * u;
    const glm::vec3 n = glm::normalize(u / r);  // ellipsoid normal at the root

    const float len = p.length * rng.range(0.9f, 1.1f);
    const float step = len / float(p.segments);
    // Dense spacing: a quarter segment, fine enough to resolve waves and curls.
    const float ds = std::min({step * 0.25f, 0.002f, st.amplitude > 0.f ? st.wavelength / 16.f : 1.f});
    const float margin = rng.range(st.margin_lo, st.margin_hi);
    const float bend_len = st.bend_len * rng.range(0.8f, 1.25f);

    // Comb away from a point in front of the forehead: hair goes up and back over the top,
    // back at the sides and down at the nape, leaving the face (+Z) clear.
    glm::vec3 away = root - glm::vec3(0.f, 0.3f * r.y, 2.f * r.z);
    glm::vec3 comb = away - glm::dot(away, n) * n;
    comb = glm::length(comb) > 1e-6f ? glm::normalize(comb) : any_perpendicular(n);
    glm::vec3 side = glm::normalize(glm::cross(n, comb));
    glm::vec3 d = glm::normalize(st.lift * n + (1.f - st.lift) * comb + rng.range(-0.15f, 0.15f) * side);

    // Dense centreline, long enough for the chord walk to stay on it.
    const size_t count = size_t(std::ceil(1.3f * len / ds)) + 2;
    centre.assign(1, root);
    glm::vec3 pos = root;
    // Hair turns towards where it falls (down, away from the head's axis and on in its
    // combed direction, so the front hair goes over the top rather than onto the face) at
    // a constant curvature 1 / bend_len: unlike adding a gravity vector, this also bends a
    // strand that starts straight up.
    glm::vec3 away_axis(root.x, 0.f, root.z);
    away_axis = glm::length(away_axis) > 1e-6f ? glm::normalize(away_axis) : comb;
    glm::vec3 comb_h(comb.x, 0.f, comb.z);
    const glm::vec3 fall = glm::normalize(glm::vec3(0, -1, 0) + 0.1f * away_axis + 0.8f * comb_h);
    const float turn = ds / bend_len, cos_turn = std::cos(turn), sin_turn = std::sin(turn);
    for (size_t k = 1; k < count; ++k) {
        float s = float(k) * ds;
        float c = glm::dot(d, fall);
        if (c > cos_turn) {
            d = fall;
        } else {
            glm::vec3 w = fall - c * d;
            w = glm::length(w) > 1e-6f ? glm::normalize(w) : comb;
            d = glm::normalize(d * cos_turn + w * sin_turn);
        }
        // Clearance ramps in over the first centimetre so the root stays on the scalp.
        glm::vec3 next = push_out(pos + d * ds, h, margin * std::min(1.f, s / 0.01f));
        glm::vec3 moved = next - pos;
        if (glm::length(moved) > 1e-9f) d = glm::normalize(moved);
        pos = pos + d * ds;  // keep the dense spacing even
        pos = push_out(pos, h, margin * std::min(1.f, s / 0.01f) * 0.999f);
        centre.push_back(pos);
    }

    // Waves and curls: offsets in a frame carried along the centreline (Gram-Schmidt
    // transport), ramped in over 3 cm so the root does not move.
    dense.resize(centre.size());
    dense[0] = root;
    glm::vec3 t0 = centre[1] - centre[0];
    t0 = glm::length(t0) > 1e-9f ? glm::normalize(t0) : n;
    glm::vec3 b1 = glm::cross(t0, n);
    b1 = glm::length(b1) > 1e-6f ? glm::normalize(b1) : any_perpendicular(t0);
    const float phase = rng.range(0.f, 2.f * kPi);
    const float amp = st.amplitude * rng.range(0.75f, 1.25f);
    const float wl = st.wavelength * rng.range(0.8f, 1.2f);
    glm::vec3 t = t0;
    for (size_t k = 1; k < centre.size(); ++k) {
        glm::vec3 e = centre[k] - centre[k - 1];
        if (glm::length(e) > 1e-9f) t = glm::normalize(e);
        b1 = b1 - glm::dot(b1, t) * t;
        b1 = glm::length(b1) > 1e-6f ? glm::normalize(b1) : any_perpendicular(t);
        glm::vec3 b2 = glm::cross(t, b1);
        float s = float(k) * ds;
        float ramp = std::min(1.f, s / 0.03f);
        ramp = ramp * ramp * (3.f - 2.f * ramp);
        float a = 2.f * kPi * s / wl + phase;
        glm::vec3 off(0.f);
        if (st.amplitude > 0.f)
            off = st.curl ? amp * ramp * (std::cos(a) * b1 + std::sin(a) * b2) : amp * ramp * std::sin(a) * b1;
        dense[k] = push_out(centre[k] + off, h, 0.0015f * std::min(1.f, s / 0.005f));
    }
    resample_chords(dense, step, p.segments, out);
}

}  // namespace

Groom make_procedural_groom(const ProceduralGroom& p, const HeadShape& shape) {
    const Style st = style_of(p.style);
    if (p.strands < 1 || p.strands > (1u << 24)) fail("procedural groom: strands must be in [1, 2^24] (got {})", p.strands);
    if (p.segments < 1 || p.segments > 255) fail("procedural groom: segments must be in [1, 255] (got {})", p.segments);
    if (!(p.length > 0.f) || !std::isfinite(p.length)) fail("procedural groom: length must be > 0 (got {})", p.length);

    // Roots: uniform by area on the scalp (uniform directions, accepted in proportion to
    // the ellipsoid's area element |R^-1 u| det R, and only on the scalp).
    const glm::vec3 r = shape.radii;
    const float inv_min_r = 1.f / std::min({r.x, r.y, r.z});
    Rng rng(p.seed * 0x2545F4914F6CDD1Dull + 17);
    std::vector<glm::vec3> roots;
    roots.reserve(p.strands);
    while (roots.size() < p.strands) {
        float z = rng.range(-1.f, 1.f), phi = rng.range(0.f, 2.f * kPi);
        float s = std::sqrt(std::max(0.f, 1.f - z * z));
        glm::vec3 u(s * std::cos(phi), s * std::sin(phi), z);
        if (!on_scalp(u)) continue;
        if (rng.uniform() * inv_min_r > glm::length(u / r)) continue;
        roots.push_back(u);
    }

    Groom g;
    g.name = "procedural";
    g.source = "procedural:" + p.style;
    g.format = "procedural";
    const uint32_t nv = p.segments + 1;
    g.positions.resize(size_t(p.strands) * nv);
    g.strand_offsets.resize(size_t(p.strands) + 1);
    for (size_t s = 0; s <= p.strands; ++s) g.strand_offsets[s] = uint32_t(s * nv);

    // Strands are independent (each has its own seed), so threads do not change the result.
    unsigned workers = std::clamp(std::thread::hardware_concurrency(), 1u, 8u);
    if (p.strands < 256) workers = 1;
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < workers; ++w) {
        pool.emplace_back([&, w] {
            std::vector<glm::vec3> centre, dense;
            for (size_t s = w; s < p.strands; s += workers) {
                uint64_t seed = (p.seed + 1) * 0x9E3779B97F4A7C15ull ^ (uint64_t(s) * 0xD1B54A32D192ED03ull);
                grow_strand(p, st, shape, roots[s], seed, centre, dense, &g.positions[s * nv]);
            }
        });
    }
    for (auto& t : pool) t.join();

    shuffle_strands(g, p.seed);
    g.validate("procedural groom");
    return g;
}

}  // namespace strandlab
