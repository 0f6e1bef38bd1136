// Reading a run directory's files in the rl tests (a header of the rl tests only): a fresh
// folder per test process, a file's bytes, curve.csv without its wall-clock columns.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lfgen::rl::run_files {

// An empty path under the temp folder, named for the test and the process.
inline std::filesystem::path fresh_dir(const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() /
      ("lfgen_rl_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::remove_all(p);
  return p;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// result.json without its wall-clock field.
inline nlohmann::json result_without_wall(const std::filesystem::path& p) {
  nlohmann::json j = nlohmann::json::parse(read(p));
  j.erase("wall_seconds");
  return j;
}

// curve.csv without its wall-clock columns (wall_seconds, steps_per_second).
inline std::string curve_without_wall(const std::filesystem::path& p) {
  std::istringstream in(read(p));
  std::string line, out;
  while (std::getline(in, line)) {
    std::vector<std::string> cols;
    std::stringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
    EXPECT_EQ(cols.size(), 15U) << line;
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (i == 9 || i == 10) continue;
      out += cols[i] + ",";
    }
    out += "\n";
  }
  return out;
}

}  // namespace lfgen::rl::run_files
