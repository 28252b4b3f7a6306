#include "pipeline/effects/culling.h"

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/core/error.h"
#include "pipeline/stages/cull.h"

namespace strandlab {

glm::mat4 hat_box_matrix(const Hat& h, float frame) {
    Transform t;
    t.translate = h.center.at(frame);
    t.rotate_deg = h.rotate_deg;
    glm::mat4 box = glm::scale(t.matrix(), h.half_extents);
    return glm::inverse(box);
}

void CullingEffect::prepare(EffectSetup& es) {
    occlusion_ = es.scene.traits().occlusion_culling;
    hat_ = es.scene.traits().hat_culling;
    if (hat_ && !es.scene.hat) fail_file(es.scene.path.string(), "effect 'hat-culling' needs a \"hat\" object");
    sort_ = es.setup.sort_segments;
    create_cull_buffers(es.res, es.setup);
}

void CullingEffect::update_frame(FrameUpdate& fu) {
    glm::uvec2 buckets = sort_buckets(fu.setup.resolution);
    uint32_t flags = shader::CULL_FRUSTUM | (occlusion_ ? shader::CULL_OCCLUSION : 0u);
    nlohmann::json rep = {{"frustum", true}, {"occlusion", occlusion_}, {"sort_buckets", buckets.y}};
    if (hat_) {
        const Hat& h = *fu.scene.hat;
        bool worn = h.worn.at(fu.frame) > 0.5f;
        glm::vec3 c = h.center.at(fu.frame);
        fu.frame_gpu.hat_box = hat_box_matrix(h, fu.frame);
        fu.frame_gpu.hat_sphere = glm::vec4(c + h.sphere_offset, h.sphere_radius);
        if (worn) flags |= shader::CULL_HAT;
        rep["hat"] = {{"worn", worn}, {"center", {c.x, c.y, c.z}}};
    }
    fu.frame_gpu.cull = glm::uvec4(flags, buckets.x, buckets.y, 0u);
    fu.report["culling"] = rep;
}

std::vector<PassPtr> CullingEffect::passes(gpu::Context& ctx) {
    std::vector<PassPtr> out;
    if (occlusion_) out.push_back(make_depth_downsample_pass(ctx));
    out.push_back(make_cull_pass(ctx, {occlusion_, hat_, false, sort_}));
    if (sort_) out.push_back(make_sort_pass(ctx));
    return out;
}

}  // namespace strandlab
