// Bounds-checked little-endian reading of a whole file held in memory, shared by the binary
// groom loaders. Every read checks the remaining size first and fails naming the file and
// what was being read, so a truncated or lying file never reads past its end.
#pragma once
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/core/error.h"

namespace strandlab::io_detail {

// The whole file; missing, unreadable or not a regular file -> Error naming it.
std::vector<uint8_t> read_file_bytes(const std::filesystem::path& file);

// Lower-case extension with the dot (".tfx").
std::string lower_extension(const std::filesystem::path& file);

class ByteReader {
public:
    ByteReader(const std::vector<uint8_t>& bytes, std::string file) : bytes_(bytes), file_(std::move(file)) {}

    size_t size() const { return bytes_.size(); }
    size_t pos() const { return pos_; }
    size_t remaining() const { return bytes_.size() - pos_; }
    const std::string& file() const { return file_; }
    void seek(size_t p, const char* what) {
        if (p > bytes_.size())
            fail_file(file_, "{} at offset {} lies beyond the end of the file ({} bytes)", what, p, bytes_.size());
        pos_ = p;
    }

    // Fails unless `count` items of `item_size` bytes remain (overflow-safe).
    void require(uint64_t count, uint64_t item_size, const char* what) const {
        if (item_size != 0 && count > remaining() / item_size)
            fail_file(file_, "file is truncated: {} needs {} x {} bytes at offset {}, but only {} remain", what,
                      count, item_size, pos_, remaining());
    }

    template <typename T>
    T read(const char* what) {
        static_assert(std::is_trivially_copyable_v<T>);
        require(1, sizeof(T), what);
        T v;
        std::memcpy(&v, bytes_.data() + pos_, sizeof(T));  // x86-64 and the formats are little-endian
        pos_ += sizeof(T);
        return v;
    }

    template <typename T>
    std::vector<T> read_array(uint64_t count, const char* what) {
        require(count, sizeof(T), what);
        std::vector<T> v(count);
        if (count) std::memcpy(v.data(), bytes_.data() + pos_, count * sizeof(T));
        pos_ += count * sizeof(T);
        return v;
    }

private:
    const std::vector<uint8_t>& bytes_;
    std::string file_;
    size_t pos_ = 0;
};

}  // namespace strandlab::io_detail
