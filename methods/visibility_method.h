// The interface every visibility back end implements (one file pair per method), and the
// registry that builds one from its name. A method declares its parameters (with defaults,
// printed by `strandlab methods` and recorded in every render's JSON), what it prepares
// offline (and how long that took), the per-frame passes it adds (they write the buffer
// `light_visibility`: 8-bit transmittance per vertex and light), and its memory.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pipeline/core/assets.h"
#include "pipeline/core/params.h"
#include "pipeline/stages/pass.h"

namespace strandlab {


struct MethodSetup {
    gpu::Context& gpu;
    Resources& res;
    const Scene& scene;
    const SceneAssets& assets;
    const FrameSetup& setup;
};

class VisibilityMethod {
public:
    virtual ~VisibilityMethod() = default;
    virtual std::string name() const = 0;
    virtual std::string description() const = 0;
    // The method's parameter table: every value configure() takes is checked against it.
    virtual ParamTable parameters() const = 0;
    // Whether the method's passes write `light_visibility` (false: every light is visible).
    virtual bool provides_visibility() const = 0;
    // Offline preparation and GPU resources; called once before the first frame.
    virtual void prepare(MethodSetup&) {}
    // Per-frame passes, recorded after raster and before shade.
    virtual std::vector<PassPtr> passes(gpu::Context&) { return {}; }
    // Memory (bytes per buffer it owns), offline seconds, notes; merged into the render JSON.
    virtual nlohmann::json report() const { return nlohmann::json::object(); }
    // The offline bake its data can come from, as a capability key of OfflineServices::bakes
    // (`strandlab bake` dispatches on it); empty: none.
    virtual std::string offline_bake() const { return {}; }

    // Resolved parameters: defaults overridden by configure().
    const nlohmann::json& params() const { return params_; }
    // Validates (pipeline/core/params.h: names, types, ranges, choices) and applies
    // overrides (name -> value) over the defaults; a bad one throws naming the method.
    void configure(const nlohmann::json& overrides);

protected:
    nlohmann::json params_ = nlohmann::json::object();
};

using MethodFactory = std::function<std::unique_ptr<VisibilityMethod>()>;

// Registration happens in methods/registry.cpp (runtime methods) and, for methods whose
// preparation needs the offline side, through register_method() at start-up.
void register_method(const std::string& name, MethodFactory f);
std::vector<std::string> method_names();
std::unique_ptr<VisibilityMethod> create_method(const std::string& name);

}  // namespace strandlab
