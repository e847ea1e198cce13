// Errors that carry where they come from: users must be told the file, the key, the value and
// what is allowed, never a bare "invalid input".
#pragma once

#include <stdexcept>
#include <string>

namespace ember {

// Base of every error ember reports to the user; what() is the complete message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A problem in user input (case file, mesh file, restart file): exit code 2.
class InputError : public Error {
 public:
  using Error::Error;
};

// A run that cannot go on (instability, escaped particle, solver failure): exit code 3.
class RunError : public Error {
 public:
  using Error::Error;
};

}  // namespace ember
