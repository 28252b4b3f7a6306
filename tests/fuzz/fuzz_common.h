// Shared by the fuzz targets: the loaders take files, so each input is written to one
// temporary file per process (reused), then loaded. The contract under test: an input either
// loads, or throws strandlab::Error whose message starts with the file's name. Any other
// exception type, or an Error that does not name the file, aborts (a libFuzzer finding), as
// does every crash, sanitizer report, leak, timeout or out-of-memory.
#pragma once
#include <fcntl.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <typeinfo>

#include <spdlog/spdlog.h>

#include "pipeline/core/error.h"

namespace strandlab::fuzz {

// A per-process folder under $TMPDIR (or /tmp), removed at exit.
inline const std::filesystem::path& work_dir() {
    static const std::filesystem::path dir = [] {
        const char* t = std::getenv("TMPDIR");
        std::filesystem::path d = std::filesystem::path(t && *t ? t : "/tmp") /
                                  ("strandlab-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(work_dir(), ec);
        });
        return d;
    }();
    return dir;
}

// Writes the bytes to work_dir()/name and returns that path.
inline std::filesystem::path write_input(const uint8_t* data, size_t size, const std::string& name) {
    const std::filesystem::path file = work_dir() / name;
    const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0) {
        std::perror("strandlab fuzz: cannot write the input file");
        std::abort();
    }
    size_t done = 0;
    while (done < size) {
        const ssize_t n = ::write(fd, data + done, size - done);
        if (n <= 0) {
            std::perror("strandlab fuzz: cannot write the input file");
            std::abort();
        }
        done += size_t(n);
    }
    ::close(fd);
    return file;
}

// Runs load(); returns true if it loaded. An Error must name `file` first.
// STRANDLAB_FUZZ_VERBOSE=1 prints each outcome (to check what the seeds do).
inline bool verbose() {
    static const bool v = std::getenv("STRANDLAB_FUZZ_VERBOSE") != nullptr;
    return v;
}

template <typename F>
bool loads_or_names_file(const std::filesystem::path& file, F&& load) {
    try {
        load();
        if (verbose()) std::fprintf(stderr, "strandlab fuzz: loaded\n");
        return true;
    } catch (const strandlab::Error& e) {
        const std::string msg = e.what();
        if (verbose()) std::fprintf(stderr, "strandlab fuzz: error: %s\n", msg.c_str());
        if (msg.rfind(file.string() + ": ", 0) != 0) {
            std::fprintf(stderr, "strandlab fuzz: the error does not name the file %s first: %s\n", file.c_str(),
                         msg.c_str());
            std::abort();
        }
        return false;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "strandlab fuzz: exception other than strandlab::Error (%s): %s\n", typeid(e).name(),
                     e.what());
        std::abort();
    } catch (...) {
        std::fprintf(stderr, "strandlab fuzz: non-std exception\n");
        std::abort();
    }
}

// The groom loaders' targets: the input loads as a groom that validate() accepts again (a
// loaded groom is whole), or fails naming the file.
template <typename Load>
int groom_input(const uint8_t* data, size_t size, const char* name, Load&& load) {
    const std::filesystem::path file = write_input(data, size, name);
    loads_or_names_file(file, [&] { load(file).validate(file.string()); });
    return 0;
}

// Quiet logging (the loaders log warnings at debug level; nothing should print per input).
inline void quiet() { spdlog::set_level(spdlog::level::off); }

}  // namespace strandlab::fuzz
