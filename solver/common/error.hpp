#pragma once
// Errors that reach the user. Every check that can fail on user input throws InputError with
// a message naming the offending key, option, file or value; the executables' main() catch it,
// print it and exit non-zero (preCICE-style checks that say what was wrong).
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace rbc {

/// Bad configuration, command line or input file: the user can fix it.
class InputError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// The numerics failed (NaN, blow-up, solver non-convergence): a diagnostic, not a user error.
class NumericalError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

namespace detail {
template <typename... Parts> std::string concat(Parts&&... parts) {
  std::ostringstream os;
  os.precision(17);
  (os << ... << std::forward<Parts>(parts));
  return os.str();
}
} // namespace detail

/// Throws InputError built from the message parts unless `condition` holds.
template <typename... Parts> void require(bool condition, Parts&&... message) {
  if (!condition) throw InputError(detail::concat(std::forward<Parts>(message)...));
}

/// Throws NumericalError built from the message parts unless `condition` holds.
template <typename... Parts> void ensure_numerics(bool condition, Parts&&... message) {
  if (!condition) throw NumericalError(detail::concat(std::forward<Parts>(message)...));
}

} // namespace rbc
