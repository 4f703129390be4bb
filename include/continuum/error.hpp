/// @file error.hpp
/// The one error type for what a user can get wrong (bad parameters, files, arguments).
#pragma once

#include <stdexcept>
#include <string>

namespace continuum {

/// Thrown for invalid user input. The message names what was wrong and is fit to print as is.
/// Derives from std::runtime_error so that OMPL's Benchmark (which catches only that) reports it.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace continuum
