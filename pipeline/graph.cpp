#include "pipeline/graph.h"

#include <set>

#include "methods/visibility_method.h"
#include "pipeline/core/error.h"
#include "pipeline/stages/stages.h"

namespace strandlab {

std::vector<std::string> PassGraph::pass_names() const {
    std::vector<std::string> out;
    for (auto& p : passes_) out.push_back(p->name());
    return out;
}

void PassGraph::record(PassContext& pc, gpu::Timer& timer) {
    std::set<std::string> written, read;
    barriers_ = 0;
    for (auto& p : passes_) {
        bool hazard = false;
        for (auto& in : p->inputs()) hazard |= written.count(in) > 0;
        for (auto& out : p->outputs()) hazard |= written.count(out) > 0 || read.count(out) > 0;
        if (hazard) {
            gpu::compute_barrier(pc.cmd);
            ++barriers_;
            written.clear();
            read.clear();
        }
        timer.begin(pc.cmd, p->name());
        p->record(pc);
        timer.end(pc.cmd);
        for (auto& in : p->inputs()) read.insert(in);
        for (auto& out : p->outputs()) written.insert(out);
    }
}

PassGraph build_frame_graph(gpu::Context& ctx, const Scene& scene, VisibilityMethod& method, const GraphOptions& opt) {
    // Effects of the production pipeline that later stages add (simulation, skinning, LOD,
    // culling, motion vectors, skin shadows) are refused until they exist, rather than
    // silently ignored.
    for (auto& e : scene.effects)
        fail_file(scene.path.string(), "effect '{}' is not implemented in this build of the pass graph", e);
    if (opt.alpha_degree != 2 && opt.alpha_degree != 5)
        fail("alpha_degree must be 2 (quadratic) or 5 (quintic), got {}", opt.alpha_degree);
    PassGraph g;
    g.add(make_clear_pass());
    g.add(make_transform_pass(ctx));
    g.add(make_mesh_raster_pass(ctx));
    g.add(make_mesh_shade_pass(ctx));
    g.add(make_atlas_alloc_pass(ctx));
    g.add(make_raster_pass(ctx));
    for (auto& p : method.passes(ctx)) g.add(std::move(p));
    g.add(make_shade_pass(ctx, method.provides_visibility()));
    g.add(make_compose_pass(ctx, opt.alpha_degree));
    return g;
}

}  // namespace strandlab
