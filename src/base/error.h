// User-facing errors. A `lfgen::Error` means the input is wrong (a spec, a task file, a value out
// of range, a missing file); its message names the problem and how to mend it. The CLI turns it
// into exit status 2 and the Python bindings into `lfgen.Error`. Internal invariants are checked
// with LFGEN_CHECK instead and indicate a bug in lfgen.
#pragma once

#include <stdexcept>
#include <string>

namespace lfgen {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Internal invariant violated: a bug in lfgen, not in the user's input.
[[noreturn]] void check_failed(const char* expr, const char* file, int line);

}  // namespace lfgen

#define LFGEN_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::lfgen::check_failed(#cond, __FILE__, __LINE__))
