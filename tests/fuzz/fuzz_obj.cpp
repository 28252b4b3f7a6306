// Wavefront OBJ through tinyobjloader (pipeline/io/obj_format.cpp), via load_mesh's dispatch.
#include "pipeline/io/groom_io.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    strandlab::fuzz::quiet();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const auto file = strandlab::fuzz::write_input(data, size, "input.obj");
    strandlab::fuzz::loads_or_names_file(file, [&] {
        strandlab::Mesh m = strandlab::load_mesh(file);
        m.validate(file.string());
        if (m.normals.size() != m.positions.size()) std::abort();
    });
    return 0;
}
