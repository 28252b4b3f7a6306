// The message of the strandlab::Error `f` throws, "" when it throws none (tests of clear
// errors: they check the message names the file, the parameter and the problem).
#pragma once
#include <functional>
#include <string>

#include "pipeline/core/error.h"

namespace strandlab::test {

inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace strandlab::test
