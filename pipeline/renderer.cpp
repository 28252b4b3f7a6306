#include "pipeline/renderer.h"

#include <chrono>

#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"
#include "pipeline/core/hair_material.h"
#include "pipeline/composition.h"
#include "pipeline/core/frame_lights.h"
#include "pipeline/dual_scattering_table.h"
#include "pipeline/stages/vertex_list.h"

namespace strandlab {

using namespace shader;

const ParamTable& pipeline_params() {
    static const ParamTable table = {
        integer("alpha_degree", 2, 2, 5, "coverage-to-alpha fit: 2 (quadratic, shipped) or 5 (quintic)"),
        integer("atlas_tiles", 0, 0, UINT32_MAX,
                "visibility atlas capacity in 32x32 tiles (the device's buffer limit is checked at start); 0 = enough "
                "for the whole screen"),
        flag("every_vertex", false,
             "shade and run the methods' per-vertex passes on every vertex of the drawn prefix, not only the visible "
             "ones (per-vertex metrics read every vertex's transmittance)"),
        flag("alias_transients", true,
             "buffers that live between two passes of a frame (the culled and sorted segment lists, the vertex "
             "list, shaded) share memory where their lifetimes do not overlap"),
        choice("raster_order", "bucket", {"bucket", "cull"},
               "with a culling effect, the order the raster draws the visible segments in: the sort pass's 32 px "
               "buckets (the talk's), or the cull pass's own order without the sort (the same atlas)"),
        choice("shaded_format", "rgb9e5", {"float", "rgb9e5"},
               "each drawn vertex's radiance in `shaded`: RGB9E5 (4 B, a 9-bit mantissa per channel and a shared "
               "exponent: lossy, at most 1/255 on 1.3 % of the training scenes' 8-bit pixels) or three floats (12 B, "
               "exact)"),
    };
    return table;
}

void apply_pipeline_params(RenderOptions& o, const nlohmann::json& overrides) {
    const nlohmann::json v = resolve_params(pipeline_params(), nlohmann::json(overrides), param_error("pipeline"));
    if (overrides.contains("alpha_degree")) o.alpha_degree = v["alpha_degree"].get<uint32_t>();
    if (overrides.contains("atlas_tiles")) o.atlas_tiles = v["atlas_tiles"].get<uint32_t>();
    if (overrides.contains("every_vertex")) o.every_vertex = v["every_vertex"].get<bool>();
    if (overrides.contains("alias_transients")) o.alias_transients = v["alias_transients"].get<bool>();
    if (overrides.contains("raster_order"))
        o.raster_order = v["raster_order"].get<std::string>() == "cull" ? RasterOrder::Cull : RasterOrder::Bucket;
    if (overrides.contains("shaded_format"))
        o.shaded_format = v["shaded_format"].get<std::string>() == "rgb9e5" ? SHADED_RGB9E5 : SHADED_FLOAT;
}

namespace {
// vkCmdUpdateBuffer takes at most 65536 bytes a call (a multiple of 4).
void update_buffer(VkCommandBuffer cmd, gpu::Buffer& dst, const void* data, size_t bytes) {
    for (size_t off = 0; off < bytes; off += 65536)
        vkCmdUpdateBuffer(cmd, dst.buffer, off, std::min<size_t>(65536, bytes - off), static_cast<const char*>(data) + off);
}
}  // namespace

Renderer::Renderer(gpu::Context& ctx, const Scene& scene, const SceneAssets& assets, VisibilityMethod& method,
                   const RenderOptions& opt)
    : ctx_(ctx), scene_(scene), assets_(assets), method_(method), opt_(opt) {
    res_ = std::make_unique<Resources>(ctx);
    timer_ = std::make_unique<gpu::Timer>(ctx);
    setup_.resolution = glm::uvec2(scene.resolution);
    uint32_t tiles_x = (setup_.resolution.x + ATLAS_TILE - 1) / ATLAS_TILE;
    uint32_t tiles_y = (setup_.resolution.y + ATLAS_TILE - 1) / ATLAS_TILE;
    uint32_t tiles = opt.atlas_tiles ? opt.atlas_tiles : tiles_x * tiles_y + tiles_x + tiles_y + 1;
    // Checked here, in 64 bits: atlas_pixels is a uint in the shaders and would wrap silently.
    const uint64_t atlas_bytes = uint64_t(tiles) * ATLAS_TILE * ATLAS_TILE * 4 * (ATLAS_LAYERS + 1);
    const uint64_t max_bytes = ctx.props.limits.maxStorageBufferRange;
    if (atlas_bytes > max_bytes) {
        const uint64_t most = max_bytes / (uint64_t(ATLAS_TILE) * ATLAS_TILE * 4 * (ATLAS_LAYERS + 1));
        if (opt.atlas_tiles)
            fail("pipeline.atlas_tiles={}: the atlas would take {} bytes, more than this device's largest storage "
                 "buffer ({} bytes); at most {} tiles",
                 tiles, atlas_bytes, max_bytes, most);
        fail_file(scene.path.string(),
                  "resolution {}x{}: the full-screen atlas ({} tiles, {} bytes) exceeds this device's largest storage "
                  "buffer ({} bytes); lower the resolution or set pipeline.atlas_tiles (at most {})",
                  setup_.resolution.x, setup_.resolution.y, tiles, atlas_bytes, max_bytes, most);
    }
    setup_.atlas_pixels = tiles * ATLAS_TILE * ATLAS_TILE;

    uint32_t lights = uint32_t(frame_lights(scene, opt.frame).size());
    setup_.light_count = lights;
    setup_.visibility_stride = (lights + 3) / 4;
    auto effects = create_scene_effects(scene);
    // The drawn-vertex buffers hold the most vertices any frame draws: every groom's, or
    // fewer where an effect bounds them (the talk: the 2M-segment cap "gives us an upper
    // bound for all per-vertex calculations and for the memory").
    uint64_t all_vertices = 0;
    for (const Groom& g : assets.grooms) all_vertices += g.vertex_count();
    setup_.drawn_vertex_capacity = all_vertices;
    for (auto& e : effects)
        if (uint64_t b = e->drawn_vertex_bound(scene, assets)) setup_.drawn_vertex_capacity = std::min(setup_.drawn_vertex_capacity, b);
    upload_static();

    setup_.sort_segments = opt.raster_order == RasterOrder::Bucket;
    EffectSetup es{ctx, *res_, scene, assets, setup_};
    for (auto& e : effects) {
        res_->set_owner("effect:" + e->name());
        e->prepare(es);
    }
    MethodSetup ms{ctx, *res_, scene, assets, setup_};
    res_->set_owner("method");
    method_.prepare(ms);
    res_->set_owner("pipeline");
    if (!res_->has("light_visibility")) res_->create("light_visibility", 16);
    graph_ = build_frame_graph(ctx, scene, method, GraphOptions{opt.alpha_degree, opt.every_vertex, opt.graph_add_order_seed}, std::move(effects),
                               *res_);
    // The transients whose lifetimes in the compiled order do not overlap share memory.
    if (opt.alias_transients)
        res_->apply_alias_plan(plan_transient_aliasing(graph_.transient_uses(*res_), gpu::buffer_alignment(ctx)));
    setup_.resolution = glm::uvec2(scene.resolution);
}

Renderer::~Renderer() = default;

void Renderer::upload_static() {
    // Hair: every groom is a model; vertices of all models in one buffer.
    std::vector<glm::vec4> pos;
    std::vector<uint32_t> flags;
    for (size_t g = 0; g < assets_.grooms.size(); ++g) {
        const Groom& gr = assets_.grooms[g];
        ModelInfo mi;
        mi.first_vertex = uint32_t(pos.size());
        mi.vertex_count = uint32_t(gr.vertex_count());
        mi.segment_count = uint32_t(gr.segment_count());
        if (mi.vertex_count > SEGMENT_MASK + 1)
            fail_file(scene_.path.string(), "groom '{}' has {} vertices; the payload's 22-bit segment index allows {}",
                      gr.name, mi.vertex_count, SEGMENT_MASK + 1);
        float radius = scene_.grooms[g].material.radius;
        for (size_t s = 0; s < gr.strand_count(); ++s)
            for (uint32_t v = gr.strand_offsets[s]; v < gr.strand_offsets[s + 1]; ++v) {
                pos.push_back(glm::vec4(gr.positions[v], gr.radius(v, radius)));
                uint32_t f = 0;
                if (v + 1 < gr.strand_offsets[s + 1]) f |= VERTEX_HAS_NEXT;
                if (v > gr.strand_offsets[s]) f |= VERTEX_HAS_PREV;
                if ((v - gr.strand_offsets[s]) & 1u) f |= VERTEX_ODD;
                flags.push_back(f);
            }
        groom_models_.push_back(mi);
        groom_bounds_.push_back(gr.bounds());
    }
    setup_.models = groom_models_;
    gpu::upload(ctx_, res_->create("positions", BufferSize{SizeUnit::GroomVertex, pos.size(), 16}), pos);
    gpu::upload(ctx_, res_->create("vertex_flags", BufferSize{SizeUnit::GroomVertex, pos.size(), 4}), flags);
    res_->create("clip_vertices", drawn_vertices(setup_, sizeof(ClipVertex)));
    res_->create("shaded", drawn_vertices(setup_, opt_.shaded_format == SHADED_RGB9E5 ? 4 : sizeof(ShadedVertex)));
    res_->mark_transient("shaded");  // shade writes every listed vertex each frame, compose reads them
    create_vertex_list_buffers(*res_, setup_);

    // Meshes: one triangle list.
    std::vector<glm::vec4> mp, mn, alb;
    std::vector<uint32_t> idx;
    for (size_t m = 0; m < assets_.meshes.size(); ++m) {
        const Mesh& me = assets_.meshes[m];
        uint32_t base = uint32_t(mp.size());
        for (size_t v = 0; v < me.positions.size(); ++v) {
            mp.push_back(glm::vec4(me.positions[v], 1.f));
            mn.push_back(glm::vec4(me.normals[v], 0.f));
        }
        for (uint32_t i : me.indices) idx.push_back(base + i);
        for (size_t t = 0; t < me.triangle_count(); ++t) alb.push_back(glm::vec4(scene_.meshes[m].albedo, 1.f));
    }
    setup_.triangle_count = uint32_t(idx.size() / 3);
    gpu::upload(ctx_, res_->create("mesh_positions", std::max<size_t>(mp.size(), 1) * 16), mp);
    gpu::upload(ctx_, res_->create("mesh_normals", std::max<size_t>(mn.size(), 1) * 16), mn);
    gpu::upload(ctx_, res_->create("mesh_albedo", std::max<size_t>(alb.size(), 1) * 16), alb);
    gpu::upload(ctx_, res_->create("mesh_indices", std::max<size_t>(idx.size(), 1) * 4), idx);

    size_t pixels = size_t(setup_.resolution.x) * setup_.resolution.y;
    res_->create("mesh_vis", BufferSize{SizeUnit::ScreenPixel, pixels, 8});
    res_->create("mesh_color", BufferSize{SizeUnit::ScreenPixel, pixels, 16});
    res_->create("mesh_depth", BufferSize{SizeUnit::ScreenPixel, pixels, 4});
    res_->create("out_color", BufferSize{SizeUnit::ScreenPixel, pixels, 16});
    res_->create("out_depth", BufferSize{SizeUnit::ScreenPixel, pixels, 4});  // composed view depth: meshes, then hair where it is dense enough
    // The compose pass's items (a header, then hair models and transparent objects) and the
    // transparents' quads, rewritten each frame (billboards face the camera).
    size_t quads = 0;
    for (const TransparentDesc& t : scene_.transparents) quads += t.quad_count();
    res_->create("compose_items", (1 + assets_.grooms.size() + scene_.transparents.size()) * 16);
    res_->create("transparents", std::max<size_t>(quads, 1) * sizeof(TransparentGpu));
    res_->create("atlas", BufferSize{SizeUnit::AtlasPixel, setup_.atlas_pixels, 4 * (ATLAS_LAYERS + 1)});
    res_->create("frame", sizeof(FrameGpu));
    res_->create("models", std::max<size_t>(setup_.models.size(), 1) * sizeof(ModelGpu));
    // What the GPU works out per model, one buffer per producer (shared/gpu_types.h).
    res_->create("model_screen", std::max<size_t>(setup_.models.size(), 1) * sizeof(glm::ivec4));
    res_->create("model_atlas", std::max<size_t>(setup_.models.size(), 1) * sizeof(shader::ModelAtlasGpu));

    // Dual-scattering tables, DS_BINS rows per groom (scene order), for the grooms that use it.
    std::vector<shader::DualScatteringBin> ds(std::max<size_t>(assets_.grooms.size(), 1) * DS_BINS);
    for (size_t g = 0; g < assets_.grooms.size(); ++g)
        if (scene_.grooms[g].material.dual_scattering) {
            auto rows = dual_scattering_table(scene_.grooms[g].material);
            std::copy(rows.begin(), rows.end(), ds.begin() + g * DS_BINS);
        }
    gpu::upload(ctx_, res_->create("dual_scattering", ds.size() * sizeof(shader::DualScatteringBin)), ds);
}

void Renderer::update_frame(VkCommandBuffer cmd, float frame) {
    CameraMatrices cam = camera_matrices(scene_, frame);
    FrameGpu f{};
    f.view_proj = cam.view_proj;
    f.view = cam.view;
    f.inv_view_proj = glm::inverse(cam.view_proj);
    float focal = float(setup_.resolution.y) / (2.f * std::tan(glm::radians(scene_.camera.fov_y_deg) * 0.5f));
    f.eye_focal = glm::vec4(cam.eye, focal);
    f.screen = glm::uvec4(setup_.resolution, setup_.atlas_pixels / (ATLAS_TILE * ATLAS_TILE),
                          uint32_t(setup_.models.size()));
    glm::vec3 env(0.f);
    auto lights = frame_lights(scene_, frame, &env);
    uint32_t n = uint32_t(lights.size());
    std::copy(lights.begin(), lights.end(), f.light);
    f.environment = glm::vec4(env, 0.f);
    f.lights = glm::uvec4(n, setup_.triangle_count, opt_.shaded_format, 0);

    // Composition order (pipeline/composition.h): hair models and transparents back to
    // front. Model slots follow the hair's order; each model gets the depth range of its
    // bounds for the 10-bit renormalized depth.
    std::vector<HairSortKey> hair_keys;
    for (uint32_t g = 0; g < assets_.grooms.size(); ++g)
        hair_keys.push_back({glm::length(groom_bounds_[g].center() - cam.eye), scene_.grooms[g].facial,
                             scene_.grooms[g].attach_to});
    FrameTransparents transparents = frame_transparents(scene_, cam, setup_.resolution);
    std::vector<ComposeEntry> order = composition_order(hair_keys, transparents.objects, scene_.composition);
    std::vector<uint32_t> slot_of(assets_.grooms.size(), 0);
    std::vector<glm::uvec4> items{glm::uvec4(uint32_t(order.size()), glm::floatBitsToUint(scene_.composition.hair_depth_alpha), 0u, 0u)};
    uint32_t slots = 0;
    compose_order_ = order;  // for composition_report(), built only when asked
    for (const ComposeEntry& e : order) {
        if (e.hair) {
            slot_of[e.index] = slots;
            items.push_back(glm::uvec4(COMPOSE_HAIR, slots++, 0u, 0u));
        } else {
            const TransparentObject& o = transparents.objects[e.index];
            items.push_back(glm::uvec4(COMPOSE_TRANSPARENT, o.first, o.count, 0u));
        }
    }
    models_.assign(assets_.grooms.size(), ModelGpu{});
    model_groom_.assign(assets_.grooms.size(), 0u);
    std::vector<ModelInfo> infos(assets_.grooms.size());
    for (uint32_t g = 0; g < assets_.grooms.size(); ++g) {
        const uint32_t slot = slot_of[g];
        const ModelInfo& mi = groom_models_[g];
        const Bounds& b = groom_bounds_[g];
        float zmin = 1e30f, zmax = -1e30f;
        for (int c = 0; c < 8; ++c) {
            glm::vec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
            float z = -(cam.view * glm::vec4(p, 1.f)).z;
            zmin = std::min(zmin, z);
            zmax = std::max(zmax, z);
        }
        zmin = std::max(zmin, scene_.camera.near);
        zmax = std::max(zmax, zmin * 1.0001f + 1e-6f);
        const HairMaterial& mat = scene_.grooms[g].material;
        ModelGpu& m = models_[slot];
        m.vertices = glm::uvec4(mi.first_vertex, mi.vertex_count, setup_.visibility_stride, g);
        m.depth_range = glm::vec4(zmin, zmax, 0.f, 0.f);
        m.material0 = glm::vec4(mat.radius, mat.beta_m, mat.beta_n, glm::radians(mat.alpha_deg));
        m.material1 = glm::vec4(hair_absorption(mat), mat.eta);
        m.lobe_scale = glm::vec4(mat.lobe_scale, 0.f);
        m.shadow = glm::vec4(fibre_transmittance(mat), mat.dual_scattering ? 1.f : 0.f, mat.ds_forward_density,
                             mat.ds_back_density);
        m.bounds_lo = glm::vec4(b.lo, 0.f);
        m.bounds_hi = glm::vec4(b.hi, 0.f);
        m.lod = glm::vec4(1.f, 0.f, 0.f, 0.f);   // full strand count, radius as authored
        m.draw = glm::uvec4(1u, 0u, 0u, 0u);     // every vertex
        infos[slot] = mi;
        model_groom_[slot] = g;
    }
    setup_.models = infos;  // in slot (composition) order
    FrameUpdate fu{frame, scene_, assets_, f, models_, model_groom_, setup_, effect_report_};
    for (auto& e : graph_.effects()) e->update_frame(fu);
    // The drawn prefixes, back to back in the drawn-vertex buffers in groom order (after LOD
    // has counted them): with every strand drawn, a vertex's slot is its global index.
    std::vector<uint32_t> slot_of_groom(model_groom_.size());
    for (uint32_t slot = 0; slot < model_groom_.size(); ++slot) slot_of_groom[model_groom_[slot]] = slot;
    uint64_t render_slots = 0;
    for (uint32_t slot : slot_of_groom) {
        models_[slot].render = glm::uvec4(uint32_t(render_slots), 0u, 0u, 0u);
        render_slots += models_[slot].vertices.y;
    }
    if (render_slots > setup_.drawn_vertex_capacity)
        fail("internal: frame {} draws {} vertices; the drawn-vertex buffers hold {}", frame, render_slots,
             setup_.drawn_vertex_capacity);
    vkCmdUpdateBuffer(cmd, res_->get("frame").buffer, 0, sizeof(FrameGpu), &f);
    if (!models_.empty()) {
        vkCmdUpdateBuffer(cmd, res_->get("models").buffer, 0, models_.size() * sizeof(ModelGpu), models_.data());
        // Empty screen bounds for transform's atomics to grow.
        std::vector<glm::ivec4> empty(models_.size(), glm::ivec4(INT32_MAX, INT32_MAX, -INT32_MAX, -INT32_MAX));
        vkCmdUpdateBuffer(cmd, res_->get("model_screen").buffer, 0, empty.size() * sizeof(glm::ivec4), empty.data());
    }
    update_buffer(cmd, res_->get("compose_items"), items.data(), items.size() * sizeof(glm::uvec4));
    if (!transparents.quads.empty())
        update_buffer(cmd, res_->get("transparents"), transparents.quads.data(),
                      transparents.quads.size() * sizeof(TransparentGpu));
    gpu::compute_barrier(cmd);
}

nlohmann::json Renderer::composition_report() const {
    nlohmann::json out = nlohmann::json::array();
    for (const ComposeEntry& e : compose_order_) {
        const bool glass = !e.hair && scene_.transparents[e.index].type == TransparentDesc::Type::Glass;
        out.push_back({{"kind", e.hair ? "hair" : glass ? "glass" : "particles"},
                       {"name", e.hair ? scene_.grooms[e.index].name : scene_.transparents[e.index].name},
                       {"sort_distance", e.key}});
    }
    return out;
}

std::vector<gpu::PassTime> Renderer::run_frame(float frame) {
    VkCommandBuffer cmd = gpu::begin_commands(ctx_);
    timer_->reset(cmd);
    update_frame(cmd, frame);
    PassContext pc{ctx_, cmd, *res_, setup_};
    graph_.record(pc, timer_.get());
    gpu::end_submit_wait(ctx_, cmd);
    return timer_->results();
}

double Renderer::run_frame_untimed(float frame) {
    VkCommandBuffer cmd = gpu::begin_commands(ctx_);
    timer_->reset(cmd);
    update_frame(cmd, frame);
    timer_->frame_begin(cmd);  // after update_frame's uploads and their barrier
    PassContext pc{ctx_, cmd, *res_, setup_};
    graph_.record(pc, nullptr);
    timer_->frame_end(cmd);
    gpu::end_submit_wait(ctx_, cmd);
    timer_->results();
    return timer_->frame_ms();
}

Image Renderer::read_image() {
    auto px = gpu::download<glm::vec4>(ctx_, res_->get("out_color"));
    Image img(int(setup_.resolution.x), int(setup_.resolution.y), 3);
    for (size_t i = 0; i < img.pixel_count(); ++i)
        for (int c = 0; c < 3; ++c) img.data[i * 3 + c] = px[i][c];
    return img;
}

std::vector<glm::vec3> Renderer::read_shaded() {
    const auto later = res_->overwritten_by("shaded");
    if (!later.empty())
        fail("read_shaded: 'shaded' shares memory with '{}', made after it (render with alias_transients off)", later[0]);
    if (opt_.shaded_format != SHADED_RGB9E5) return gpu::download<glm::vec3>(ctx_, res_->get("shaded"));
    auto words = gpu::download<uint32_t>(ctx_, res_->get("shaded"));
    std::vector<glm::vec3> out(words.size());
    for (size_t i = 0; i < words.size(); ++i) out[i] = shader::unpack_rgb9e5(words[i]);
    return out;
}

AtlasFrame Renderer::read_atlas_frame() {
    std::vector<shader::ModelAtlasGpu> models(model_groom_.size());
    gpu::download(ctx_, res_->get("model_atlas"), models.data(), models.size() * sizeof(shader::ModelAtlasGpu));
    return atlas_frame(models, model_groom_, scene_, setup_.atlas_pixels / (ATLAS_TILE * ATLAS_TILE));
}

RenderResult Renderer::render() { return render_at(opt_.frame); }

RenderResult Renderer::render_at(float frame) {
    RenderResult r;
    const auto w0 = std::chrono::steady_clock::now();
    for (int i = 0; i < opt_.warmup_frames ||
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count() < opt_.warmup_s;
         ++i)
        run_frame_untimed(frame);
    // Each timed frame twice, back to back: once with every pass timed on its own (the
    // per-pass medians), once as it runs (the whole-frame median).
    std::vector<std::vector<gpu::PassTime>> runs;
    std::vector<double> frames;
    for (int i = 0; i < std::max(opt_.timed_frames, 1); ++i) {
        runs.push_back(run_frame(frame));
        frames.push_back(run_frame_untimed(frame));
    }
    auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
        return v[v.size() / 2];
    };
    for (size_t p = 0; p < runs[0].size(); ++p) {
        std::vector<double> ms;
        for (auto& run : runs) ms.push_back(run[p].ms);
        const double m = median(ms);
        r.passes.push_back({runs[0][p].name, m, runs[0][p].owner});
        r.frame_ms += m;
    }
    r.gpu_frame_ms = median(frames);
    r.gpu_frame_ms_min = *std::min_element(frames.begin(), frames.end());
    r.gpu_frame_ms_max = *std::max_element(frames.begin(), frames.end());
    r.image = read_image();
    for (auto& [name, bytes] : res_->sizes()) {
        r.memory[name] = bytes;
        r.memory_owner[name] = res_->owner(name);
        r.memory_rule[name] = res_->size_rule(name);
    }
    r.alias_heap_bytes = res_->alias_heap_bytes();
    for (auto& [name, offset] : res_->alias_offsets()) r.alias_offsets[name] = offset;
    for (auto& m : setup_.models) r.segments += m.segment_count;
    r.pass_names = graph_.pass_names();
    r.dropped_passes = graph_.dropped();
    return r;
}

}  // namespace strandlab
