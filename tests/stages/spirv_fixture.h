// The build's SPIR-V for reflection tests: a program's words and its reflection.
#pragma once
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "pipeline/gpu/program.h"

namespace strandlab::test {

inline std::vector<uint32_t> spirv_words(const std::string& path) {
    std::ifstream f(path, std::ios::binary | std::ios::ate);
    if (!f) {
        ADD_FAILURE() << "cannot open " << path;
        return {};
    }
    std::vector<uint32_t> words(size_t(f.tellg()) / 4);
    f.seekg(0);
    f.read(reinterpret_cast<char*>(words.data()), std::streamsize(words.size() * 4));
    return words;
}

// The reflection of <shader_dir>/<program>.spv.
inline gpu::SpirvInfo reflect(const std::string& program) {
    const std::string path = gpu::shader_dir() + "/" + program + ".spv";
    return gpu::reflect_spirv(spirv_words(path), path);
}

}  // namespace strandlab::test
