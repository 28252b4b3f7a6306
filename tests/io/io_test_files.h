// Helpers for loader tests: a per-test temporary directory, a little-endian byte builder,
// and a check that a call throws strandlab::Error naming the file and the problem.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline/core/error.h"

namespace strandlab::test {

class TempDir {
public:
    TempDir() {
        static std::atomic<int> counter{0};
        const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = std::filesystem::temp_directory_path() /
               ("strandlab-" + std::string(info ? info->name() : "test") + "-" + std::to_string(::getpid()) + "-" +
                std::to_string(counter++));
        std::filesystem::create_directories(dir_);
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(dir_, ec);
    }
    std::filesystem::path path(const std::string& name) const { return dir_ / name; }
    std::filesystem::path write(const std::string& name, const std::vector<uint8_t>& bytes) const {
        const auto p = path(name);
        std::ofstream out(p, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        return p;
    }
    std::filesystem::path write_text(const std::string& name, const std::string& text) const {
        return write(name, std::vector<uint8_t>(text.begin(), text.end()));
    }

private:
    std::filesystem::path dir_;
};

class Bytes {
public:
    template <typename T>
    Bytes& put(T v) {
        const size_t at = b_.size();
        b_.resize(at + sizeof(T));
        std::memcpy(b_.data() + at, &v, sizeof(T));
        return *this;
    }
    Bytes& put_chars(const char* s, size_t n) {
        for (size_t i = 0; i < n; ++i) b_.push_back(static_cast<uint8_t>(s[i]));
        return *this;
    }
    Bytes& pad_to(size_t size) {
        b_.resize(size, 0);
        return *this;
    }
    template <typename T>
    void set(size_t at, T v) { std::memcpy(b_.data() + at, &v, sizeof(T)); }
    size_t size() const { return b_.size(); }
    const std::vector<uint8_t>& bytes() const { return b_; }
    std::vector<uint8_t> truncated(size_t n) const { return {b_.begin(), b_.begin() + std::min(n, b_.size())}; }

private:
    std::vector<uint8_t> b_;
};

// Runs f, expects strandlab::Error whose message starts with the file name and contains `word`.
template <typename F>
void expect_file_error(F&& f, const std::filesystem::path& file, const std::string& word) {
    try {
        f();
        ADD_FAILURE() << "expected an error about " << file << " (" << word << ")";
    } catch (const strandlab::Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.rfind(file.string() + ":", 0), 0u) << msg;
        EXPECT_NE(msg.find(word), std::string::npos) << "'" << word << "' not in: " << msg;
    }
}

}  // namespace strandlab::test
