// TressFX 2.0 text .tfx (pipeline/io/tfx_format.cpp; seeds and dictionary are text, so mutations mostly stay on the text path).
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return strandlab::fuzz::groom_input(data, size, "input.tfx", [](const auto& f) { return strandlab::load_tfx(f); });
}
