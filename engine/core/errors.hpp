#pragma once
/// Exception types thrown at the engine's boundaries (style.md §9). Each message names the
/// quantity, the offending value and the rule it broke.

#include <stdexcept>
#include <string>

namespace dem {

/// Invalid input: a parameter outside its allowed range, a malformed config.
class ConfigError : public std::invalid_argument {
public:
    using std::invalid_argument::invalid_argument;
};

/// The simulation cannot go on: a non-finite force or position, a broken invariant.
class SimulationError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Reading or writing a file failed (thrown by campaign/, never by the engine).
class IoError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace dem
