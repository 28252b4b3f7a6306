// Cem Yuksel's .hair (pipeline/io/hair_format.cpp).
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return strandlab::fuzz::groom_input(data, size, "input.hair", [](const auto& f) { return strandlab::load_hair(f); });
}
