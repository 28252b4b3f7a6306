#include "methods/reference/exact_visibility_method.h"

#include <chrono>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"
#include "pipeline/gpu/buffer.h"

namespace strandlab {

ParamTable ExactVisibilityMethod::parameters() const {
    return {integer("threads", 0, 0, 4096, "CPU threads for the offline trace (0: all)")};
}

void ExactVisibilityMethod::set_table(VisibilityTable table, const VisibilityStats& stats) {
    table_ = std::move(table);
    stats_ = stats;
}

void ExactVisibilityMethod::prepare(MethodSetup& ms) {
    const int threads = params().value("threads", 0);
    if (!table_) {
        VisibilityOptions opt;
        opt.frame = frame_;
        opt.threads = uint32_t(threads);
        opt.progress = progress_;
        table_ = compute_exact_visibility(ms.scene, ms.assets, opt, &stats_);
    }
    offline_s_ = stats_.build_s + stats_.time_s;

    // light_visibility is indexed by GLOBAL vertex index (grooms in scene order, as the
    // vertex buffer), not by model slot (far to near): the table is already in that order.
    uint64_t nv = 0;
    for (auto& g : ms.assets.grooms) nv += g.vertex_count();
    const std::string where = ms.scene.path.empty() ? std::string("scene") : ms.scene.path.string();
    if (table_->vertex_count != nv || table_->light_count != ms.setup.light_count ||
        table_->transmittance.size() != size_t(nv) * table_->light_count)
        fail_file(where, "exact-visibility table is {} vertices x {} lights; the renderer has {} x {}",
                  table_->vertex_count, table_->light_count, nv, ms.setup.light_count);
    const uint32_t stride = ms.setup.visibility_stride;
    std::vector<uint32_t> packed = pack_visibility(*table_, stride);
    memory_bytes_ = std::max<uint64_t>(packed.size() * 4, 4);
    gpu::Buffer& buf = ms.res.create("light_visibility", memory_bytes_);
    if (!packed.empty()) gpu::upload(ms.gpu, buf, packed);
    vertices_ = table_->vertex_count;
    lights_ = table_->light_count;
    table_.reset();  // the GPU holds it now
    spdlog::info("exact-visibility: {} vertices x {} lights, {} rays in {:.2f} s ({:.3f} Mrays/s), build {:.2f} s",
                 vertices_, lights_, stats_.rays, stats_.time_s, stats_.rays_per_s() * 1e-6, stats_.build_s);
}

void ExactVisibilityMethod::defer_to_pose(const Scene& scene, const SceneAssets& assets) {
    VisibilityTable lit;
    for (auto& g : assets.grooms) lit.vertex_count += uint32_t(g.vertex_count());
    lit.light_count = uint32_t(frame_lights(scene, frame_).size());
    lit.transmittance.assign(size_t(lit.vertex_count) * lit.light_count, 1.f);
    set_table(std::move(lit), VisibilityStats{});
}

void ExactVisibilityMethod::trace_current_pose(gpu::Context& ctx, Renderer& renderer, const Scene& scene,
                                               const SceneAssets& assets, float frame) {
    const int threads = params().value("threads", 0);
    const std::vector<glm::vec4> positions = gpu::download<glm::vec4>(ctx, renderer.resources().get("positions"));
    VisibilityOptions opt;
    opt.frame = frame;
    opt.threads = uint32_t(std::max(threads, 0));
    opt.progress = progress_;
    const VisibilityTable table = compute_exact_visibility(scene, posed_assets(scene, assets, positions, frame), opt, &stats_);
    offline_s_ += stats_.build_s + stats_.time_s;
    const std::vector<uint32_t> packed = pack_visibility(table, renderer.setup().visibility_stride);
    gpu::Buffer& buf = renderer.resources().get("light_visibility");
    if (packed.size() * 4 > buf.size)
        fail("exact-visibility: the traced pose has {} words, light_visibility holds {} bytes", packed.size(), buf.size);
    if (!packed.empty()) gpu::upload(ctx, buf, packed);
    frame_ = frame;
}

nlohmann::json ExactVisibilityMethod::report() const {
    return {{"offline_s", offline_s_},
            {"build_s", stats_.build_s},
            {"trace_s", stats_.time_s},
            {"rays", stats_.rays},
            {"queries", stats_.queries},
            {"crossings", stats_.crossings},
            {"stopped_rays", stats_.stopped},
            {"rays_per_s", stats_.rays_per_s()},
            {"memory_bytes", memory_bytes_},
            {"vertices", vertices_},
            {"lights", lights_},
            {"notes",
             "offline Embree trace of every (vertex, shadow-casting light) ray, no per-frame pass; transmittance "
             "quantized to 1/255 like every method (a ray stops once below half that step); lights with shadows:false are not traced (1)"}};
}

}  // namespace strandlab
