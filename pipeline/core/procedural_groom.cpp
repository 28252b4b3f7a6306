// Procedural grooms on the procedural head: head hair and fur on the scalp, a beard and
// eyebrows on the face. Each strand is grown as a dense centreline (out along the skin
// normal and a combed direction, bent by a gravity-like curvature, kept outside the skull and
// neck), then displaced (waves, curls), and finally resampled into `segments` chords of
// exactly equal length summing to the strand length.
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

// The facial regions, also in unit-sphere coordinates u (root = radii * u). Both lie below
// the hairline with room to spare (eyebrows >= 0.06 below it in u.y, the beard >= 0.12), so
// no facial root is ever a scalp root.

// Eyebrows: an arched band on each side of the face's centre line, for |u.x| in [0.12, 0.5]
// (t from 0 at the inner end to 1 at the tail). The centre rises from u.y = 0.04 to 0.09 at
// t = 0.6, where real brows peak, and falls back to 0.04; the band is 0.07 high (7 mm) at the
// inner end, thinning to 0.028 at the tail. That puts the roots at u.z 0.86-0.99.
float brow_t(const glm::vec3& u) { return (std::abs(u.x) - 0.12f) / 0.38f; }
bool on_eyebrows(const glm::vec3& u, const HeadShape&) {
    float t = brow_t(u);
    if (!(t >= 0.f && t <= 1.f) || u.z <= 0.f) return false;
    float centre = 0.04f + 0.05f * std::sin(kPi * std::pow(t, 1.36f));
    return std::abs(u.y - centre) < 0.035f * (1.f - 0.6f * t);
}

// Beard: the front (u.z > 0.2, back to the jaw's hinge) below a cheek line, in the azimuth
// a = atan2(|u.x|, u.z): under the nose at u.y = -0.36 (the upper lip), dipping to -0.45 at
// a = 0.35 (the mouth's corners, below the cheekbones) and rising to -0.2 at the jaw's hinge
// (a = 1.37); less the mouth (an ellipse of half-axes 0.26 x 0.055 around u.y = -0.53) and
// what the neck covers (roots at least 3 mm outside its cylinder), so the beard's lowest roots
// are under the chin.
bool on_beard(const glm::vec3& u, const HeadShape& h) {
    if (u.z <= 0.2f) return false;
    float a = std::atan2(std::abs(u.x), u.z);
    float top = a < 0.35f ? -0.36f - 0.09f * a / 0.35f : -0.45f + 0.25f * std::min(1.f, (a - 0.35f) / 1.02f);
    if (u.y >= top) return false;
    float mx = u.x / 0.26f, my = (u.y + 0.53f) / 0.055f;
    if (mx * mx + my * my < 1.f) return false;
    return std::hypot(u.x * h.radii.x, u.z * h.radii.z) > h.neck_radius + 0.003f;
}

glm::vec3 any_perpendicular(const glm::vec3& t) {
    glm::vec3 a = std::abs(t.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    return glm::normalize(glm::cross(t, a));
}

// Where a style's roots are and which way its strands go, one per region. Roots are drawn
// uniformly on the unit-sphere cap u.z in [z_lo, 1] that holds the region (the whole sphere
// for the scalp, which keeps the head-hair styles' draws as they were), then kept if
// `contains` says so. `aim` is the direction the strand is combed in at the root before it
// is projected onto the skin's tangent plane; `fall` is the direction it turns towards, given
// the root and that combed direction. `hug` > 0 removes that fraction of the outward part of
// `fall` (along the skin's normal under the strand) at each step, where the skin does not
// face down, so facial hair follows the face instead of leaving it; under the chin it hangs.
struct Placement {
    float z_lo;
    bool (*contains)(const glm::vec3& u, const HeadShape& h);
    glm::vec3 (*aim)(const glm::vec3& u, const glm::vec3& root, const glm::vec3& r);
    glm::vec3 (*fall)(const glm::vec3& root, const glm::vec3& comb);
    float hug;
};

const Placement kScalp{
    -1.f, [](const glm::vec3& u, const HeadShape&) { return on_scalp(u); },
    // Comb away from a point in front of the forehead: hair goes up and back over the top,
    // back at the sides and down at the nape, leaving the face (+Z) clear.
    [](const glm::vec3&, const glm::vec3& root, const glm::vec3& r) { return root - glm::vec3(0.f, 0.3f * r.y, 2.f * r.z); },
    // Down, away from the head's axis and on in its combed direction, so the front hair goes
    // over the top rather than onto the face.
    [](const glm::vec3& root, const glm::vec3& comb) {
        glm::vec3 away_axis(root.x, 0.f, root.z);
        away_axis = glm::length(away_axis) > 1e-6f ? glm::normalize(away_axis) : comb;
        glm::vec3 comb_h(comb.x, 0.f, comb.z);
        return glm::normalize(glm::vec3(0, -1, 0) + 0.1f * away_axis + 0.8f * comb_h);
    },
    0.f};

// A beard grows down the face (under the chin, down towards the neck) and hangs down and a
// little forward.
const Placement kBeard{
    0.2f, on_beard, [](const glm::vec3&, const glm::vec3&, const glm::vec3&) { return glm::vec3(0.f, -1.f, 0.15f); },
    [](const glm::vec3&, const glm::vec3&) { return glm::normalize(glm::vec3(0.f, -1.f, 0.25f)); }, 0.8f};

// Eyebrow hairs point away from the centre line, rising at about 30 degrees at the inner end
// and almost level at the tail, and keep to the skin (no gravity). The region's lowest u.z is
// 0.864, inside the cap from 0.84.
const Placement kEyebrows{
    0.84f, on_eyebrows,
    [](const glm::vec3& u, const glm::vec3&, const glm::vec3&) {
        float t = std::clamp(brow_t(u), 0.f, 1.f);
        return glm::vec3(u.x < 0.f ? -1.f : 1.f, 0.1f + 0.45f * (1.f - t), 0.f);
    },
    [](const glm::vec3&, const glm::vec3& comb) { return comb; }, 1.f};

struct Style {
    float lift;        // weight of the skin normal in the initial direction (rest: combed)
    float bend_len;    // the direction turns towards `fall` by ds / bend_len per step
    float margin_lo, margin_hi;  // centreline clearance above the skull (metres)
    float amplitude;   // wave amplitude or curl radius (metres)
    float wavelength;  // wave length or curl pitch (metres)
    bool curl;         // helix (curly) instead of a planar wave
    float wave_ramp;   // waves and curls ramp in over this length from the root (metres)
    const Placement* place;
};

// Facial hair is short, so its curls ramp in over millimetres rather than the head hair's 3 cm
// (which would leave a 4 cm beard straight), and it keeps closer to the skin.
const struct {
    const char* name;
    Style style;
} kStyles[] = {
    {"straight", {0.2f, 0.035f, 0.002f, 0.008f, 0.f, 1.f, false, 0.03f, &kScalp}},
    {"wavy", {0.2f, 0.035f, 0.003f, 0.009f, 0.004f, 0.045f, false, 0.03f, &kScalp}},
    {"curly", {0.35f, 0.045f, 0.005f, 0.012f, 0.004f, 0.014f, true, 0.03f, &kScalp}},
    {"fur", {0.85f, 0.4f, 0.001f, 0.002f, 0.f, 1.f, false, 0.03f, &kScalp}},
    {"beard", {0.12f, 0.02f, 0.0015f, 0.003f, 0.0012f, 0.007f, true, 0.006f, &kBeard}},
    {"eyebrows", {0.1f, 0.015f, 0.0003f, 0.0008f, 0.f, 1.f, false, 0.03f, &kEyebrows}},
};

Style style_of(const std::string& name) {
    for (const auto& s : kStyles)
        if (name == s.name) return s.style;
    fail("procedural groom: unknown style '{}' (known: {})", name, procedural_style_names());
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
    const Placement& pl = *st.place;

    const float len = p.length * rng.range(0.9f, 1.1f);
    const float step = len / float(p.segments);
    // Dense spacing: a quarter segment, fine enough to resolve waves and curls.
    const float ds = std::min({step * 0.25f, 0.002f, st.amplitude > 0.f ? st.wavelength / 16.f : 1.f});
    const float margin = rng.range(st.margin_lo, st.margin_hi);
    const float bend_len = st.bend_len * rng.range(0.8f, 1.25f);

    glm::vec3 away = pl.aim(u, root, r);
    glm::vec3 comb = away - glm::dot(away, n) * n;
    comb = glm::length(comb) > 1e-6f ? glm::normalize(comb) : any_perpendicular(n);
    glm::vec3 side = glm::normalize(glm::cross(n, comb));
    glm::vec3 d = glm::normalize(st.lift * n + (1.f - st.lift) * comb + rng.range(-0.15f, 0.15f) * side);

    // Dense centreline, long enough for the chord walk to stay on it.
    const size_t count = size_t(std::ceil(1.3f * len / ds)) + 2;
    centre.assign(1, root);
    glm::vec3 pos = root;
    // Hair turns towards where it falls at a constant curvature 1 / bend_len: unlike adding
    // a gravity vector, this also bends a strand that starts straight up.
    const glm::vec3 fall = pl.fall(root, comb);
    const float turn = ds / bend_len, cos_turn = std::cos(turn), sin_turn = std::sin(turn);
    for (size_t k = 1; k < count; ++k) {
        float s = float(k) * ds;
        glm::vec3 f = fall;
        if (pl.hug > 0.f) {
            glm::vec3 nl = glm::normalize(pos / (r * r));  // skin normal under the strand
            float w = pl.hug * std::clamp(1.f + nl.y / 0.7f, 0.f, 1.f);
            glm::vec3 g = fall - w * std::max(0.f, glm::dot(fall, nl)) * nl;
            if (glm::length(g) > 1e-6f) f = glm::normalize(g);
        }
        float c = glm::dot(d, f);
        if (c > cos_turn) {
            d = f;
        } else {
            glm::vec3 w = f - c * d;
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
    // transport), ramped in (3 cm on the scalp) so the root does not move.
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
        float ramp = std::min(1.f, s / st.wave_ramp);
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

bool is_procedural_style(const std::string& name) {
    return std::any_of(std::begin(kStyles), std::end(kStyles), [&](const auto& s) { return name == s.name; });
}

std::string procedural_style_names() {
    std::string known;
    for (const auto& s : kStyles) known += (known.empty() ? "" : ", ") + std::string(s.name);
    return known;
}

Groom make_procedural_groom(const ProceduralGroom& p, const HeadShape& shape) {
    const Style st = style_of(p.style);
    if (p.strands < 1 || p.strands > (1u << 24)) fail("procedural groom: strands must be in [1, 2^24] (got {})", p.strands);
    if (p.segments < 1 || p.segments > 255) fail("procedural groom: segments must be in [1, 255] (got {})", p.segments);
    if (!(p.length > 0.f) || !std::isfinite(p.length)) fail("procedural groom: length must be > 0 (got {})", p.length);

    // Roots: uniform by area in the style's region (uniform directions on the region's cap,
    // accepted in proportion to the ellipsoid's area element |R^-1 u| det R, and only in it).
    const glm::vec3 r = shape.radii;
    const float inv_min_r = 1.f / std::min({r.x, r.y, r.z});
    Rng rng(p.seed * 0x2545F4914F6CDD1Dull + 17);
    std::vector<glm::vec3> roots;
    roots.reserve(p.strands);
    while (roots.size() < p.strands) {
        float z = rng.range(st.place->z_lo, 1.f), phi = rng.range(0.f, 2.f * kPi);
        float s = std::sqrt(std::max(0.f, 1.f - z * z));
        glm::vec3 u(s * std::cos(phi), s * std::sin(phi), z);
        if (!st.place->contains(u, shape)) continue;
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
