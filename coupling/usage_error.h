#pragma once
// Bad user input: the message names the entry (or the file and line), the value and what is
// allowed. The commands exit with 2 on it, before any output is written.
#include <stdexcept>

namespace softimpact::coupling {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

} // namespace softimpact::coupling
