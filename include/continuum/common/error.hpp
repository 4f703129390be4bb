/// @file error.hpp
/// The library's errors: what a user can get wrong (InputError) and what should never happen
/// (InternalError), both an Error. Nothing else is thrown through the public API (std::bad_alloc
/// aside); the CLI maps InputError to exit code 2 and everything else to 1.
#pragma once

#include <stdexcept>
#include <string>

namespace continuum {

/// Base of every error the library throws. Derives from std::runtime_error so that OMPL's
/// Benchmark (which catches only that) reports it.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// Invalid user input: bad parameters, files, arguments, an index out of range. The message
/// names what was wrong and is fit to print as is.
class InputError : public Error {
 public:
  explicit InputError(const std::string& message) : Error(message) {}
};

/// A broken invariant inside the library (a bug): the message says which.
class InternalError : public Error {
 public:
  explicit InternalError(const std::string& message) : Error(message) {}
};

}  // namespace continuum
