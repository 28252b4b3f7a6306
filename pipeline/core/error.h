// Errors the user can act on: every one names the file (or scene key) and the problem.
// The CLI catches strandlab::Error, prints it and exits non-zero; nothing else is caught,
// so a programming error is never silently turned into a partial result.
#pragma once
#include <fmt/format.h>
#include <stdexcept>
#include <string>

namespace strandlab {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Error about a specific file: "FILE: message".
template <typename... Args>
[[noreturn]] void fail_file(const std::string& file, fmt::format_string<Args...> f, Args&&... args) {
    throw Error(file + ": " + fmt::format(f, std::forward<Args>(args)...));
}

template <typename... Args>
[[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) {
    throw Error(fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace strandlab
