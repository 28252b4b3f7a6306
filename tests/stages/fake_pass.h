// A pass that declares what it reads and writes and records nothing: the graph's rules
// (tests/stages/test_graph_compile.cpp) and the transients' lifetimes
// (test_transient_alias.cpp) on frames of made-up passes.
#pragma once
#include <string>
#include <utility>
#include <vector>

#include "pipeline/stages/pass.h"

namespace strandlab::test {

// Reads `reads`, produces `writes` (as a fill would); with `modifier`, also runs the
// cull_finalize program (reads frame, reads and writes cull_state without clearing it).
class FakePass : public Pass {
public:
    FakePass(gpu::Context& ctx, std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
             bool modifier = false)
        : Pass(ctx), name_(std::move(name)) {
        touches(std::move(reads), std::move(writes));
        if (modifier) program("cull_finalize");
    }
    std::string name() const override { return name_; }
    void record(PassContext&) override {}

private:
    std::string name_;
};

}  // namespace strandlab::test
