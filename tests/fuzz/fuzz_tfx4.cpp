// TressFX 4.0 binary .tfx (pipeline/io/tfx_format.cpp; seeds are binary files, so mutations mostly stay on the binary path).
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return strandlab::fuzz::groom_input(data, size, "input.tfx", [](const auto& f) { return strandlab::load_tfx(f); });
}
