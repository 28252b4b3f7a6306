// Cem Yuksel's .hair (pipeline/io/hair_format.cpp).
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto file = strandlab::fuzz::write_input(data, size, "input.hair");
    strandlab::fuzz::loads_or_names_file(file, [&] {
        const strandlab::Groom g = strandlab::load_hair(file);
        // A loaded groom is whole: validate() must accept it again.
        g.validate(file.string());
    });
    return 0;
}
