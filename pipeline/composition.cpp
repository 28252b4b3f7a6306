#include "pipeline/composition.h"

#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/core/rng.h"

namespace strandlab {

using shader::TransparentGpu;

namespace {

glm::mat3 rotation_deg(const glm::vec3& deg) {  // XYZ Euler, as scene transforms
    glm::mat4 r(1.f);
    r = glm::rotate(r, glm::radians(deg.z), glm::vec3(0, 0, 1));
    r = glm::rotate(r, glm::radians(deg.y), glm::vec3(0, 1, 0));
    r = glm::rotate(r, glm::radians(deg.x), glm::vec3(1, 0, 0));
    return glm::mat3(r);
}

// Pixel bounds of the quad's corners; the whole screen if a corner is behind the eye.
glm::ivec4 screen_bounds(const TransparentGpu& q, const CameraMatrices& cam, glm::uvec2 res) {
    const glm::ivec4 full(0, 0, int(res.x) - 1, int(res.y) - 1);
    glm::vec2 lo(1e30f), hi(-1e30f);
    for (int k = 0; k < 4; ++k) {
        glm::vec3 p = glm::vec3(q.center) + ((k & 1) ? 1.f : -1.f) * glm::vec3(q.axis_u) +
                      ((k & 2) ? 1.f : -1.f) * glm::vec3(q.axis_v);
        glm::vec4 c = cam.view_proj * glm::vec4(p, 1.f);
        if (!(c.w > 1e-6f)) return full;
        glm::vec2 px = (glm::vec2(c) / c.w * 0.5f + 0.5f) * glm::vec2(res);
        lo = glm::min(lo, px);
        hi = glm::max(hi, px);
    }
    glm::ivec4 b(int(std::floor(lo.x)) - 1, int(std::floor(lo.y)) - 1, int(std::ceil(hi.x)) + 1, int(std::ceil(hi.y)) + 1);
    if (b.x > full.z || b.y > full.w || b.z < 0 || b.w < 0) return glm::ivec4(1, 1, 0, 0);  // off screen: empty
    return glm::ivec4(std::max(b.x, 0), std::max(b.y, 0), std::min(b.z, full.z), std::min(b.w, full.w));
}

}  // namespace

FrameTransparents frame_transparents(const Scene& scene, const CameraMatrices& cam, glm::uvec2 resolution) {
    FrameTransparents out;
    const glm::vec3 up = glm::normalize(scene.camera.up);
    for (const TransparentDesc& t : scene.transparents) {
        TransparentObject obj;
        obj.first = uint32_t(out.quads.size());
        obj.distance = glm::length(t.center - cam.eye) + t.sort_bias;
        if (t.type == TransparentDesc::Type::Glass) {
            glm::mat3 r = rotation_deg(t.rotate_deg);
            TransparentGpu q{};
            q.center = glm::vec4(t.center, float(shader::TRANSPARENT_GLASS));
            q.axis_u = glm::vec4(r * glm::vec3(0.5f * t.size.x, 0.f, 0.f), 0.f);
            q.axis_v = glm::vec4(r * glm::vec3(0.f, 0.5f * t.size.y, 0.f), 0.f);
            q.color = glm::vec4(t.color, t.opacity);
            out.quads.push_back(q);
        } else {
            SplitMix64 rng(t.seed * 0x9E3779B97F4A7C15ull + 0x51);
            std::vector<std::pair<float, TransparentGpu>> ps;
            for (uint32_t i = 0; i < t.count; ++i) {
                glm::vec3 r;  // drawn one by one: argument evaluation order is unspecified
                for (int c = 0; c < 3; ++c) r[c] = rng.range(-1.f, 1.f);
                glm::vec3 p = t.center + t.extent * r;
                glm::vec3 f = p - cam.eye;
                float dist = glm::length(f);
                f = dist > 1e-9f ? f / dist : glm::vec3(0, 0, -1);
                glm::vec3 right = glm::cross(f, up);
                right = glm::length(right) > 1e-6f ? glm::normalize(right) : glm::vec3(1, 0, 0);
                glm::vec3 down = glm::cross(f, right);
                TransparentGpu q{};
                q.center = glm::vec4(p, float(shader::TRANSPARENT_PARTICLE));
                q.axis_u = glm::vec4(right * t.radius, t.softness);
                q.axis_v = glm::vec4(down * t.radius, 0.f);
                q.color = glm::vec4(t.color, t.opacity);
                ps.push_back({dist, q});
            }
            std::stable_sort(ps.begin(), ps.end(), [](auto& a, auto& b) { return a.first > b.first; });
            for (auto& p : ps) out.quads.push_back(p.second);
        }
        obj.count = uint32_t(out.quads.size()) - obj.first;
        out.objects.push_back(obj);
    }
    for (TransparentGpu& q : out.quads) q.screen = screen_bounds(q, cam, resolution);
    return out;
}

std::vector<ComposeEntry> composition_order(const std::vector<HairSortKey>& hair,
                                            const std::vector<TransparentObject>& objects,
                                            const CompositionSettings& settings) {
    std::vector<ComposeEntry> e;
    for (uint32_t g = 0; g < hair.size(); ++g) e.push_back({true, g, hair[g].distance + settings.hair_bias});
    if (settings.facial_first)
        for (uint32_t g = 0; g < hair.size(); ++g) {
            if (!hair[g].facial || hair[g].character.empty()) continue;
            for (uint32_t o = 0; o < hair.size(); ++o)
                if (!hair[o].facial && hair[o].character == hair[g].character)
                    e[g].key = std::max(e[g].key, hair[o].distance + settings.hair_bias + 1e-3f);
        }
    for (uint32_t i = 0; i < objects.size(); ++i) e.push_back({false, i, objects[i].distance});
    std::stable_sort(e.begin(), e.end(), [](const ComposeEntry& a, const ComposeEntry& b) { return a.key > b.key; });
    return e;
}

}  // namespace strandlab
