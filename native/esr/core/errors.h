// esr/core/errors.h: the exception types of the library and ESR_CHECK.
//
// Bad input throws InvalidInputError (a std::invalid_argument, hence ValueError in Python).
// A broken invariant or an algorithm that gives up throws RemeshError. Nothing in the library
// asserts, aborts or exits on data: a crash inside Blender would lose the user's work.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace esr {

/// The input cannot be processed as given; the message names what is wrong and where.
struct InvalidInputError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

/// The algorithm failed or an internal invariant broke; the input was fine.
struct RemeshError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The caller asked to stop (progress callback); nothing of the result is kept.
struct Cancelled : RemeshError {
    using RemeshError::RemeshError;
};

namespace detail {
[[noreturn]] inline void check_failed(const char* file, int line, const std::string& what)
{
    std::ostringstream s;
    s << what << " (internal check failed at " << file << ":" << line << ")";
    throw RemeshError(s.str());
}
}  // namespace detail

}  // namespace esr

/// An invariant check that stays on in release builds and throws RemeshError instead of aborting.
#define ESR_CHECK(cond, msg)                                                  \
    do {                                                                      \
        if (!(cond)) {                                                        \
            std::ostringstream esr_check_stream_;                             \
            esr_check_stream_ << msg;                                         \
            ::esr::detail::check_failed(__FILE__, __LINE__, esr_check_stream_.str()); \
        }                                                                     \
    } while (0)
