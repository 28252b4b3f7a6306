// What every compiled frame must satisfy (PassGraph::compile): each pass runs after every
// other pass that writes what it reads. Returns the first violation, empty when none.
#pragma once
#include <algorithm>
#include <string>

#include "pipeline/graph.h"

namespace strandlab::test {

inline std::string data_order_violation(const PassGraph& g) {
    const auto& passes = g.passes();
    for (size_t i = 0; i < passes.size(); ++i)
        for (auto& r : passes[i]->inputs())
            for (size_t j = i + 1; j < passes.size(); ++j) {
                const auto& w = passes[j]->outputs();
                if (std::find(w.begin(), w.end(), r) != w.end())
                    return "'" + passes[i]->name() + "' reads '" + r + "', which '" + passes[j]->name() +
                           "' writes after it";
            }
    return {};
}

}  // namespace strandlab::test
