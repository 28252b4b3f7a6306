// PLY (ASCII and binary) through the body check and assimp (pipeline/io/offline/ply_io.cpp),
// via load_mesh's dispatch as the full binary registers it.
#include "pipeline/io/groom_io.h"
#include "pipeline/io/offline/ply_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    strandlab::enable_ply_loading();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto file = strandlab::fuzz::write_input(data, size, "input.ply");
    strandlab::fuzz::loads_or_names_file(file, [&] {
        strandlab::Mesh m = strandlab::load_mesh(file);
        m.validate(file.string());
        if (m.normals.size() != m.positions.size()) std::abort();
    });
    return 0;
}
