#include "pipeline/graph.h"

#include <algorithm>
#include <functional>
#include <set>

#include "methods/visibility_method.h"
#include "pipeline/core/error.h"
#include "pipeline/stages/stages.h"
#include "pipeline/stages/vertex_list.h"

namespace strandlab {

std::vector<std::string> PassGraph::pass_names() const {
    std::vector<std::string> out;
    for (auto& p : passes_) out.push_back(p->name());
    return out;
}

void PassGraph::record(PassContext& pc, gpu::Timer* timer) {
    std::set<std::string> written, read;
    barriers_ = 0;
    for (size_t i = 0; i < passes_.size(); ++i) {
        auto& p = passes_[i];
        bool hazard = false;
        for (auto& in : p->inputs()) hazard |= written.count(in) > 0;
        for (auto& out : p->outputs()) hazard |= written.count(out) > 0 || read.count(out) > 0;
        // The hazard sets ignore a timed record's extra barriers, so that both records
        // derive the same hazards (a redundant barrier is harmless).
        if (hazard) {
            ++barriers_;
            written.clear();
            read.clear();
        }
        if (hazard || (timer && i > 0)) gpu::compute_barrier(pc.cmd);
        if (timer) timer->begin(pc.cmd, p->name(), owners_[i]);
        p->record(pc);
        if (timer) timer->end(pc.cmd);
        for (auto& in : p->inputs()) read.insert(in);
        for (auto& out : p->outputs()) written.insert(out);
    }
}

std::vector<std::string> PassGraph::effect_names() const {
    std::vector<std::string> out;
    for (auto& e : effects_) out.push_back(e->name());
    return out;
}

std::vector<std::unique_ptr<Effect>> create_scene_effects(const Scene& scene) {
    // The scene's effects and, first, the effects they require (each once). An effect
    // without an implementation is refused rather than silently ignored.
    std::vector<std::unique_ptr<Effect>> out;
    std::set<std::string> added;
    std::function<void(const std::string&, const std::string&)> add = [&](const std::string& name,
                                                                         const std::string& why) {
        if (added.count(name)) return;
        auto e = create_effect(name);
        if (!e) fail_file(scene.path.string(), "effect '{}'{} is not implemented in this build", name, why);
        added.insert(name);
        for (auto& r : e->requires_effects()) add(r, fmt::format(" (required by '{}')", name));
        out.push_back(std::move(e));
    };
    for (auto& e : scene.effects) add(e, "");
    // Stable order that honours runs_after(): move each effect behind those it follows.
    for (bool moved = true; moved;) {
        moved = false;
        for (size_t i = 0; i < out.size() && !moved; ++i)
            for (auto& after : out[i]->runs_after())
                for (size_t j = i + 1; j < out.size() && !moved; ++j)
                    if (out[j]->name() == after) {
                        auto e = std::move(out[i]);
                        out.erase(out.begin() + long(i));
                        out.insert(out.begin() + long(j), std::move(e));
                        moved = true;
                    }
    }
    return out;
}

PassGraph build_frame_graph(gpu::Context& ctx, const Scene&, VisibilityMethod& method, const GraphOptions& opt,
                            std::vector<std::unique_ptr<Effect>> effects) {
    if (opt.alpha_degree != 2 && opt.alpha_degree != 5)
        fail("alpha_degree must be 2 (quadratic) or 5 (quintic), got {}", opt.alpha_degree);
    PassGraph g;
    auto slot = [&](PassSlot s) {
        for (auto& e : effects)
            for (auto& p : e->passes(ctx, s)) g.add(std::move(p), "effect:" + e->name());
    };
    g.add(make_clear_pass());
    slot(PassSlot::BeforeTransform);
    g.add(make_transform_pass(ctx));
    // The meshes before the AfterTransform slot: occlusion culling tests against their depth.
    g.add(make_mesh_raster_pass(ctx));
    // Passes with their owners (for time accounting).
    using Owned = std::vector<std::pair<PassPtr, std::string>>;
    auto collect = [&](PassSlot s) {
        Owned v;
        for (auto& e : effects)
            for (auto& p : e->passes(ctx, s)) v.emplace_back(std::move(p), "effect:" + e->name());
        return v;
    };
    auto add_all = [&](Owned& v) {
        for (auto& [p, owner] : v)
            if (p) g.add(std::move(p), owner);
    };
    Owned before_shade = collect(PassSlot::BeforeMeshShade), after_transform = collect(PassSlot::AfterTransform),
          method_passes;
    for (auto& p : method.passes(ctx)) method_passes.emplace_back(std::move(p), "method");
    // The pipeline passes' variants follow the buffers the frame's passes produce, not the
    // names of the effects that asked for them.
    std::set<std::string> produced;
    for (auto& p : g.passes())
        for (auto& o : p->outputs()) produced.insert(o);
    for (auto* list : {&before_shade, &after_transform, &method_passes})
        for (auto& [p, owner] : *list)
            for (auto& o : p->outputs()) produced.insert(o);
    // A BeforeMeshShade pass (skin shadows) may read a buffer that no pass so far wrote and
    // that a later pass builds for its own use (the density volume of the volume-raymarch or
    // probes method, or of the simulation): that pass moves ahead, so the frame builds it once.
    std::set<std::string> written;
    for (auto& p : g.passes())
        for (auto& o : p->outputs()) written.insert(o);
    for (auto& bp : before_shade)
        for (auto& in : bp.first->inputs())
            for (auto* later : {&after_transform, &method_passes})
                for (auto& [q, owner] : *later)
                    if (q && !written.count(in)) {
                        auto outs = q->outputs();
                        if (std::find(outs.begin(), outs.end(), in) == outs.end()) continue;
                        for (auto& o : outs) written.insert(o);
                        g.add(std::move(q), owner);
                    }
    add_all(before_shade);
    g.add(make_mesh_shade_pass(ctx, produced.count("skin_shadow") > 0, produced.count("shadow_depth") > 0));
    add_all(after_transform);
    g.add(make_atlas_alloc_pass(ctx));
    // When a pass sorts the visible segments (culling), the rasterizer draws that list.
    bool culled = produced.count("raster_list") > 0;
    g.add(make_raster_pass(ctx, culled));
    // What shade and the methods' per-vertex passes run on: the visible vertices.
    g.add(make_vertex_list_pass(ctx, opt.every_vertex ? shader::VERTEX_LIST_ALL
                                     : culled         ? shader::VERTEX_LIST_VISIBLE
                                                      : shader::VERTEX_LIST_DRAWN));
    add_all(method_passes);
    g.add(make_shade_pass(ctx, method.provides_visibility()));
    g.add(make_compose_pass(ctx, opt.alpha_degree));
    slot(PassSlot::AfterCompose);
    g.effects() = std::move(effects);
    return g;
}

}  // namespace strandlab
