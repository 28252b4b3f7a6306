// unshadowed: no self-shadowing. The lower bound on cost and the upper bound on error:
// it adds no pass and every light reaches every vertex.
#pragma once
#include "methods/visibility_method.h"

namespace strandlab {
class UnshadowedMethod : public VisibilityMethod {
public:
    std::string name() const override { return "unshadowed"; }
    std::string description() const override { return "no self-shadowing: every light reaches every vertex"; }
    ParamTable parameters() const override { return {}; }
    bool provides_visibility() const override { return false; }
    nlohmann::json report() const override;
};
}  // namespace strandlab
