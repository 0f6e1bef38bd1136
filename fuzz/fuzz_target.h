// lfgen's fuzz targets (see fuzz/README.md). A target is a function of the input's bytes that
// feeds them to one of lfgen's readers, as a user's file would reach it, and goes on with what
// the reader returned (building an env, mapping a task) the way the CLI would. The reader may
// refuse the input with lfgen::Error: that is the contract. Anything else is a finding: another
// exception, a crash, a sanitizer report, a hang or an allocation past libFuzzer's limit.
//
// Built with LFGEN_LIBFUZZER (`make fuzz`: clang, -fsanitize=fuzzer,address,undefined), each
// target file becomes its own libFuzzer binary through LFGEN_FUZZ_TARGET. Built without it (the
// normal build), the files are linked into fuzz_regression_test, which runs every target on
// every file of fuzz/regressions/TARGET/ and of its seed corpus (fuzz/seeds.txt).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.h"
#include "lfgen/lf_gen.h"
#include "oomdp/spec.h"

namespace lfgen::fuzz {

using Target = void (*)(std::string_view input);

struct TargetEntry {
  std::string name;  // as in fuzz/regressions/NAME and fuzz/seeds.txt
  Target run;
};

// The targets linked into this binary (the regression test's; a libFuzzer binary has one).
inline std::vector<TargetEntry>& targets() {
  static std::vector<TargetEntry> list;
  return list;
}

inline bool add_target(const char* name, Target run) {
  targets().push_back({name, run});
  return true;
}

// Runs `fn`, taking lfgen::Error as the expected refusal of a bad input.
template <class F>
void refusal_allowed(F&& fn) {
  try {
    fn();
  } catch (const Error&) {
  }
}

// The crafter domain as the CLI sees it: the shipped spec and its LF_Gen result, read once.
struct Crafter {
  oomdp::Spec spec;
  LfGenResult lf;
};
inline const Crafter& crafter() {
  static const Crafter c = [] {
    Crafter x;
    x.spec = oomdp::load_spec(LFGEN_SOURCE_DIR "/src/domains/crafter/crafter.yaml");
    x.lf = lf_gen(x.spec);
    return x;
  }();
  return c;
}

}  // namespace lfgen::fuzz

#ifdef LFGEN_LIBFUZZER
#define LFGEN_FUZZ_TARGET(name, fn)                                                   \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
    fn(std::string_view(reinterpret_cast<const char*>(data), size));                  \
    return 0;                                                                         \
  }
#else
// One target per file: the registration's name can be the same in each.
#define LFGEN_FUZZ_TARGET(name, fn)                                       \
  namespace {                                                             \
  const bool lfgen_fuzz_registered = ::lfgen::fuzz::add_target(name, fn); \
  }
#endif
