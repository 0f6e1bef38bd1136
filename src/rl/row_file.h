// RowFile (internal to src/rl/train.cc): a text file the run appends rows to (curve.csv,
// eval.csv), cut back on resume to the size its checkpoint recorded.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "base/error.h"

namespace lfgen::rl::training {

// A text file the run appends rows to (curve.csv, eval.csv): cut back to `bytes` on resume.
class RowFile {
 public:
  RowFile() = default;
  void open(const std::filesystem::path& path, const char* header, std::uintmax_t* bytes) {
    path_ = path;
    if (*bytes > 0) {
      // The checkpoint recorded this many bytes: a file that is gone or shorter was cut or
      // replaced after it, and resuming would leave a hole in the rows.
      std::error_code ec;
      const std::uintmax_t have = std::filesystem::file_size(path, ec);
      if (ec || have < *bytes) {
        throw Error("'" + path.string() + "' is " +
                    (ec ? std::string("missing")
                        : "shorter than the checkpoint recorded (" + std::to_string(have) + " < " +
                              std::to_string(*bytes) + " bytes)") +
                    ": the run cannot resume; delete the run directory to start again");
      }
      std::filesystem::resize_file(path, *bytes);
      out_.open(path, std::ios::app | std::ios::binary);
    } else {
      out_.open(path, std::ios::trunc | std::ios::binary);
      out_ << header;
      out_.flush();
      *bytes = std::filesystem::file_size(path);
    }
    if (!out_) throw Error("cannot write '" + path.string() + "'");
    open_ = true;
  }
  void write(const std::string& row) {
    if (open_) out_ << row;
  }
  // Flushes and returns the file's size (for the checkpoint).
  std::uintmax_t flush() {
    if (!open_) return 0;
    out_.flush();
    if (!out_) throw Error("cannot write '" + path_.string() + "': is the disk full?");
    return std::filesystem::file_size(path_);
  }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  bool open_ = false;
};

}  // namespace lfgen::rl::training
