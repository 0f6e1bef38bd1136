#include "experiment/run_files.h"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include <fmt/format.h>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::experiment {

namespace fs = std::filesystem;

namespace {

// A run's CSV file (curve.csv, eval.csv): the header's column names and the rows of `task`.
struct CsvRows {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  int col(const std::string& name, const fs::path& csv) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return static_cast<int>(i);
    }
    throw Error(fmt::format("'{}' has no column '{}': delete the run folder to redo it",
                            csv.string(), name));
  }
};

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) cells.push_back(cell);
  return cells;
}

CsvRows task_rows(const fs::path& csv, int task) {
  std::ifstream in(csv);
  if (!in) throw Error(fmt::format("run file '{}' is missing", csv.string()));
  CsvRows out;
  std::string line;
  std::getline(in, line);
  out.header = split_csv_line(line);
  const int c_task = out.col("task", csv);
  while (std::getline(in, line)) {
    auto cells = split_csv_line(line);
    if (cells.size() != out.header.size()) {
      throw Error(
          fmt::format("'{}' has a damaged row: delete the run folder to redo it", csv.string()));
    }
    if (cells[c_task] == std::to_string(task)) out.rows.push_back(std::move(cells));
  }
  return out;
}

// A cell of a run's CSV file as a number; anything else is a damaged file, named.
template <typename T>
T cell(const std::string& text, const fs::path& csv) {
  T v{};
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || p != end) {
    throw Error(fmt::format("'{}' has a damaged cell {}: delete the run folder to redo it",
                            csv.string(), quote(text)));
  }
  return v;
}

}  // namespace

std::vector<CurvePoint> target_curve(const std::string& path, int task_index, long long offset) {
  const fs::path csv(path);
  const CsvRows t = task_rows(csv, task_index);
  const int c_step = t.col("release_step", csv), c_ret = t.col("return", csv),
            c_succ = t.col("success", csv), c_len = t.col("length", csv);
  std::vector<CurvePoint> out;
  out.reserve(t.rows.size());
  for (const auto& r : t.rows) {
    out.push_back({cell<long long>(r[c_step], csv) - offset, cell<int>(r[c_succ], csv) != 0,
                   cell<double>(r[c_ret], csv), cell<int>(r[c_len], csv)});
  }
  return out;
}

std::vector<EvalPoint> target_evals(const std::string& path, int task_index) {
  const fs::path csv(path);
  const CsvRows t = task_rows(csv, task_index);
  const int c_step = t.col("task_step", csv), c_s = t.col("success_rate", csv),
            c_g = t.col("greedy_success_rate", csv), c_r = t.col("mean_return", csv),
            c_gr = t.col("greedy_mean_return", csv);
  std::vector<EvalPoint> out;
  out.reserve(t.rows.size());
  for (const auto& r : t.rows) {
    out.push_back({cell<long long>(r[c_step], csv), cell<double>(r[c_s], csv),
                   cell<double>(r[c_g], csv), cell<double>(r[c_r], csv),
                   cell<double>(r[c_gr], csv)});
  }
  return out;
}

}  // namespace lfgen::experiment
