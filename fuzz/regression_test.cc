// Every fuzz target on every file of fuzz/regressions/TARGET/ (inputs that once crashed,
// hung or over-allocated, kept after the fix) and of its seed corpus (fuzz/seeds.txt). Built
// with the normal compiler; a crash or an exception other than lfgen::Error fails it.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "base/files.h"
#include "fuzz/fuzz_target.h"

namespace lfgen::fuzz {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot(LFGEN_SOURCE_DIR);

// Files matching `pattern` ('*' in the last component only), sorted.
std::vector<fs::path> glob(const std::string& pattern) {
  const fs::path p = kRoot / pattern;
  const std::string name = p.filename().string();
  const auto star = name.find('*');
  std::vector<fs::path> out;
  if (!fs::is_directory(p.parent_path())) return out;
  for (const auto& e : fs::directory_iterator(p.parent_path())) {
    if (!e.is_regular_file()) continue;
    const std::string f = e.path().filename().string();
    bool match = f == name;
    if (star != std::string::npos) {
      const std::string prefix = name.substr(0, star), suffix = name.substr(star + 1);
      match =
          f.size() >= prefix.size() + suffix.size() && f.starts_with(prefix) && f.ends_with(suffix);
    }
    if (match) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::map<std::string, std::vector<fs::path>> seed_files() {
  std::map<std::string, std::vector<fs::path>> seeds;
  std::ifstream in(kRoot / "fuzz/seeds.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string target, pattern;
    fields >> target >> pattern;
    for (auto& f : glob(pattern)) seeds[target].push_back(f);
  }
  return seeds;
}

void run_all(const TargetEntry& t, const std::vector<fs::path>& files) {
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const std::string bytes = read_file(f.string());
    EXPECT_NO_THROW(t.run(bytes)) << t.name << " on " << f;
  }
}

TEST(FuzzRegression, EveryTargetIsLinkedAndHasSeeds) {
  const auto seeds = seed_files();
  EXPECT_EQ(targets().size(), 8U);
  for (const auto& t : targets()) {
    EXPECT_TRUE(seeds.count(t.name) && !seeds.at(t.name).empty()) << t.name << " has no seeds";
  }
}

TEST(FuzzRegression, SeedsRunClean) {
  const auto seeds = seed_files();
  for (const auto& t : targets()) {
    if (seeds.count(t.name)) run_all(t, seeds.at(t.name));
  }
}

TEST(FuzzRegression, FindingsStayFixed) {
  int files = 0;
  for (const auto& t : targets()) {
    std::vector<fs::path> found;
    const fs::path dir = kRoot / "fuzz/regressions" / t.name;
    if (fs::is_directory(dir)) {
      for (const auto& e : fs::directory_iterator(dir)) {
        if (e.is_regular_file()) found.push_back(e.path());
      }
    }
    std::sort(found.begin(), found.end());
    files += static_cast<int>(found.size());
    run_all(t, found);
  }
  RecordProperty("regression_files", files);
}

}  // namespace
}  // namespace lfgen::fuzz
