#pragma once
/// Invariant checks (style.md §9).
///   DEM_CHECK(cond, msg)  always on; throws dem::SimulationError with file, line and msg.
///   DEM_ASSERT(cond, msg) debug builds only (NDEBUG removes it); for hot loops.
/// msg is any expression convertible to std::string, evaluated only on failure.

#include <string>

#include "engine/core/errors.hpp"

namespace dem::detail {
[[noreturn]] inline void check_failed(const char* cond, const char* file, int line,
                                      const std::string& msg) {
    throw SimulationError(std::string(file) + ":" + std::to_string(line) + ": check `" + cond +
                          "` failed: " + msg);
}
}  // namespace dem::detail

#define DEM_CHECK(cond, msg)                                                 \
    do {                                                                     \
        if (!(cond)) ::dem::detail::check_failed(#cond, __FILE__, __LINE__, (msg)); \
    } while (false)

#ifdef NDEBUG
#define DEM_ASSERT(cond, msg) \
    do {                      \
    } while (false)
#else
#define DEM_ASSERT(cond, msg) DEM_CHECK(cond, msg)
#endif
