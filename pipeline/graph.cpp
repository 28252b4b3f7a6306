#include "pipeline/graph.h"

#include <algorithm>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <tuple>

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
        // A transient sharing memory with one touched since the last barrier (its last pass
        // may still run while this one writes or reads the same bytes under another name).
        for (const auto* names : {&p->inputs(), &p->outputs()})
            for (auto& r : *names)
                for (auto& a : pc.res.aliases(r)) hazard |= written.count(a) > 0 || read.count(a) > 0;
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

void PassGraph::compile(const std::vector<std::string>& kept, const Resources* res) {
    const size_t n = passes_.size();
    dropped_.clear();
    std::vector<std::vector<std::string>> in(n), out(n);
    for (size_t i = 0; i < n; ++i) {
        in[i] = passes_[i]->inputs();
        out[i] = passes_[i]->outputs();
    }
    auto has = [](const std::vector<std::string>& v, const std::string& s) {
        return std::find(v.begin(), v.end(), s) != v.end();
    };
    // Each resource's writers, in two kinds: producers write it without reading an earlier
    // value (or clear it first: a fill declared with touches()), modifiers read and write it
    // (atomics into it, a state carried over from the last frame).
    std::map<std::string, std::vector<size_t>> producers, modifiers;
    for (size_t i = 0; i < n; ++i)
        for (auto& r : out[i])
            (!has(in[i], r) || passes_[i]->clears(r) ? producers : modifiers)[r].push_back(i);
    // Shared producers: where several owners' passes produce a resource, the resource's
    // owner's stay; a pass all of whose outputs another owner provides so is dropped.
    std::vector<bool> shared_out(n, false);
    if (res) {
        std::vector<int> provided(n, 0);  // outputs another owner provides
        for (auto& [r, list] : producers) {
            std::set<std::string> owners;
            for (size_t j : list) owners.insert(owners_[j]);
            const std::string owner = res->owner(r);
            if (owners.size() < 2 || !owners.count(owner)) continue;
            for (size_t j : list)
                if (owners_[j] != owner) ++provided[j];
        }
        for (size_t i = 0; i < n; ++i) shared_out[i] = provided[i] > 0 && provided[i] == int(out[i].size());
        for (auto* writers : {&producers, &modifiers})
            for (auto& [r, list] : *writers)
                list.erase(std::remove_if(list.begin(), list.end(), [&](size_t j) { return shared_out[j]; }),
                           list.end());
    }
    // The order comes from the data alone: a resource's producer runs before its modifier,
    // and both before its readers. Two writers of one kind leave the order undefined, so
    // they are refused (the fix is a resource for each: what ModelGpu's GPU-written fields
    // became, shared/gpu_types.h).
    auto name_of = [&](size_t i) { return passes_[i]->name() + " (" + owners_[i] + ")"; };
    for (auto* writers : {&producers, &modifiers})
        for (auto& [r, list] : *writers)
            if (list.size() > 1)
                fail("internal: the pass graph cannot order '{}' and '{}': both {} '{}'", name_of(list[0]),
                     name_of(list[1]), writers == &producers ? "produce" : "read and write", r);
    std::vector<std::set<size_t>> after(n);  // after[i]: the passes i must follow
    for (size_t i = 0; i < n; ++i) {
        if (shared_out[i]) continue;
        auto follow = [&](const std::map<std::string, std::vector<size_t>>& writers, const std::string& r) {
            auto w = writers.find(r);
            if (w == writers.end()) return;
            for (size_t j : w->second)
                if (j != i) after[i].insert(j);
        };
        for (auto& r : in[i]) {
            follow(producers, r);
            if (!has(out[i], r)) follow(modifiers, r);  // a reader follows the modifier too
        }
        for (auto& r : out[i])
            if (has(in[i], r) && !passes_[i]->clears(r)) follow(producers, r);  // a modifier follows the producer
    }
    // Waves: a pass runs one wave after the last pass it follows, so the passes of one wave
    // are independent (one barrier before each wave). Inside a wave, by name: the order does
    // not depend on the order the passes were added in.
    std::vector<int> wave(n, -1), state(n, 0);  // state 0: not visited, 1: on the path, 2: done
    std::function<int(size_t)> wave_of = [&](size_t i) {
        if (state[i] == 2) return wave[i];
        if (state[i] == 1) fail("internal: the pass graph has a cycle through '{}'", name_of(i));
        state[i] = 1;
        int w = 0;
        for (size_t j : after[i]) w = std::max(w, wave_of(j) + 1);
        state[i] = 2;
        return wave[i] = w;
    };
    std::vector<size_t> order;
    for (size_t i = 0; i < n; ++i)
        if (!shared_out[i]) {
            wave_of(i);
            order.push_back(i);
        }
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
        return std::make_tuple(wave[a], passes_[a]->name(), owners_[a]) < std::make_tuple(wave[b], passes_[b]->name(), owners_[b]);
    });

    // Liveness, back to front: a pass is live when it writes a kept resource or one that a
    // later live pass reads.
    std::set<std::string> needed(kept.begin(), kept.end());
    std::vector<bool> live(n, false);
    for (size_t i = 0; i < n; ++i)
        if (shared_out[i]) dropped_.push_back(passes_[i]->name() + " (" + owners_[i] + ": shared producer)");
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const size_t i = *it;
        for (auto& r : out[i]) live[i] = live[i] || needed.count(r) > 0;
        if (live[i])
            for (auto& r : in[i]) needed.insert(r);
    }
    std::vector<PassPtr> passes;
    std::vector<std::string> owners;
    for (size_t i : order) {
        if (!live[i]) {
            dropped_.push_back(passes_[i]->name());
            continue;
        }
        passes.push_back(std::move(passes_[i]));
        owners.push_back(owners_[i]);
    }
    passes_ = std::move(passes);
    owners_ = std::move(owners);
}

std::vector<TransientUse> PassGraph::transient_uses(const Resources& res) const {
    std::map<std::string, TransientUse> uses;
    for (uint32_t i = 0; i < passes_.size(); ++i) {
        const Pass& p = *passes_[i];
        std::vector<std::string> touched = p.inputs();
        touched.insert(touched.end(), p.outputs().begin(), p.outputs().end());
        for (auto& r : touched) {
            if (!res.transient(r)) continue;
            auto [it, fresh] = uses.try_emplace(r, TransientUse{r, res.size_of(r), i, i});
            if (!fresh) {
                it->second.last = i;
                continue;
            }
            // Its first pass must make it from nothing: memory shared with others holds their
            // bytes before that pass.
            const bool reads = std::find(p.inputs().begin(), p.inputs().end(), r) != p.inputs().end();
            const bool writes = std::find(p.outputs().begin(), p.outputs().end(), r) != p.outputs().end();
            if (!writes || (reads && !p.clears(r)))
                fail("internal: transient buffer '{}' is {} by pass '{}' before any pass of the frame writes it",
                     r, writes ? "read and written" : "read", p.name());
        }
    }
    std::vector<TransientUse> out;
    for (auto& [name, u] : uses) out.push_back(u);
    return out;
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
                            std::vector<std::unique_ptr<Effect>> effects, const Resources& res) {
    if (opt.alpha_degree != 2 && opt.alpha_degree != 5)
        fail("alpha_degree must be 2 (quadratic) or 5 (quintic), got {}", opt.alpha_degree);
    // Every pass of the frame, in no particular order: compile() orders them by the resources
    // they read and write.
    using Owned = std::vector<std::pair<PassPtr, std::string>>;
    Owned passes;
    for (auto& e : effects)
        for (auto& p : e->passes(ctx)) passes.emplace_back(std::move(p), "effect:" + e->name());
    for (auto& p : method.passes(ctx)) passes.emplace_back(std::move(p), "method");
    // The pipeline passes' variants follow the buffers the other passes produce, not the
    // names of the effects that asked for them.
    std::set<std::string> produced;
    for (auto& [p, owner] : passes)
        for (auto& o : p->outputs()) produced.insert(o);
    // When a pass culls the segments, the rasterizer draws the visible ones, the atlas space
    // follows their bounds, and shading runs on their vertices. The list is the sort's
    // raster_list, or without a sort (pipeline.raster_order=cull) the cull pass's own cull_list.
    const bool culled = produced.count("cull_list") > 0;
    const std::string raster_list = produced.count("raster_list") ? "raster_list" : "cull_list";
    passes.emplace_back(make_clear_pass(), "pipeline");
    passes.emplace_back(make_transform_pass(ctx), "pipeline");
    passes.emplace_back(make_mesh_raster_pass(ctx), "pipeline");
    passes.emplace_back(make_mesh_shade_pass(ctx, produced.count("skin_shadow") > 0, produced.count("shadow_depth") > 0),
                        "pipeline");
    passes.emplace_back(make_atlas_alloc_pass(ctx, culled), "pipeline");
    passes.emplace_back(make_raster_pass(ctx, culled, raster_list), "pipeline");
    passes.emplace_back(make_vertex_list_pass(ctx, opt.every_vertex ? shader::VERTEX_LIST_ALL
                                                   : culled         ? shader::VERTEX_LIST_VISIBLE
                                                                    : shader::VERTEX_LIST_DRAWN),
                        "pipeline");
    passes.emplace_back(make_shade_pass(ctx, method.provides_visibility()), "pipeline");
    passes.emplace_back(make_compose_pass(ctx, opt.alpha_degree), "pipeline");
    if (opt.add_order_seed) {  // tests: the order must come from the data alone
        std::mt19937 rng(opt.add_order_seed);
        std::shuffle(passes.begin(), passes.end(), rng);
    }
    PassGraph g;
    for (auto& [p, owner] : passes) g.add(std::move(p), owner);
    // The frame's outputs: the image and depth, the method's per-vertex answer (read back by
    // the experiments) and what the effects export.
    std::vector<std::string> kept{"out_color", "out_depth", "light_visibility"};
    for (auto& e : effects)
        for (auto& o : e->frame_outputs()) kept.push_back(o);
    g.compile(kept, &res);
    g.effects() = std::move(effects);
    return g;
}

}  // namespace strandlab
