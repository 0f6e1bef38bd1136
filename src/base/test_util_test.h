// Helpers of the base layer's tests: the message an action throws, and a fresh temporary folder.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>

#include "base/error.h"

namespace lfgen::testing {

// What `fn` throws as lfgen::Error, or "(no error)".
inline std::string message(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// An empty folder TMP/lfgen_<suite>_<pid>/<name>, made afresh.
inline std::filesystem::path temp_folder(const std::string& suite, const std::string& name) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() /
                                  ("lfgen_" + suite + "_" + std::to_string(getpid())) / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

}  // namespace lfgen::testing
