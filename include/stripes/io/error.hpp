#pragma once
// Errors that reach the user as one line and a defined exit status (docs/cli.md).
#include <sstream>
#include <stdexcept>
#include <string>

namespace stripes::io {

// Bad input: missing/malformed case file, unknown key, out-of-range or non-numeric value.
// The command prints "stripes: error: <what>" and exits with status 2, writing no output file.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The physics has no answer for this input (e.g. no steady uniform flow exists): exit status 3.
class NoSolution : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// An internal failure: a library or the system failed where the input was fine (a PETSc/HDF5 error
// that is not about the input, a full disk, no memory): exit status 4.
class InternalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A number as it appears in a message (significant digits, no trailing zeros).
inline std::string format_number(double x, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

// f(): a value a factory builds (a law, a column); the factory's std::invalid_argument about its
// parameters becomes an InputError "what: <message>".
template <class F>
auto built(const std::string& what, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    throw InputError(what + ": " + e.what());
  }
}

inline constexpr int kExitInput = 2;
inline constexpr int kExitNoSolution = 3;
inline constexpr int kExitInternal = 4;

}  // namespace stripes::io
