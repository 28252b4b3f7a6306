// USC-HairSalon .data, through the extension dispatch (pipeline/io/hairsalon_format.cpp, groom_dispatch.cpp).
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    return strandlab::fuzz::groom_input(data, size, "input.data", [](const auto& f) { return strandlab::load_groom(f); });
}
