#include "base/files.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen {

std::string read_file(const std::string& path, std::size_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status) &&
      (!ec || ec == std::errc::no_such_file_or_directory || ec == std::errc::not_a_directory)) {
    throw Error("cannot read " + quote(path) + ": it does not exist; check the path");
  }
  if (ec) {  // a loop of symbolic links, a name too long, a folder that cannot be searched
    throw Error("cannot read " + quote(path) + ": " + ec.message() + "; check the path");
  }
  if (!fs::is_regular_file(status)) {
    throw Error("cannot read " + quote(path) + ": it is not a regular file");
  }
  const auto size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw Error("cannot read " + quote(path) + ": it holds " + std::to_string(size) +
                " bytes, more than the " + std::to_string(max_bytes) +
                " lfgen reads for such a file; is it the right file?");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot read " + quote(path) + ": check that it is readable");
  // Read straight into the string, sized once: the file's bytes are held once, not two or three
  // times over (a stream's buffer and its copy), which matters for a file near the cap.
  std::string bytes;
  if (!ec) bytes.reserve(static_cast<std::size_t>(std::min<std::uintmax_t>(size, max_bytes)));
  std::array<char, 1 << 16> chunk{};
  while (in.read(chunk.data(), chunk.size()), in.gcount() > 0) {
    bytes.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
    if (bytes.size() > max_bytes) {  // it grew while we read it
      throw Error("cannot read " + quote(path) + ": it holds more than " +
                  std::to_string(max_bytes) + " bytes");
    }
  }
  if (in.bad()) throw Error("cannot read " + quote(path) + ": a read error occurred");
  return bytes;
}

bool folder_writable(const std::string& dir) {
  return ::access(dir.c_str(), W_OK) == 0;
}

void write_file_if_changed(const std::string& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && fs::file_size(path, ec) == bytes.size() && !ec &&
      read_file(path) == bytes) {
    return;
  }
  write_file_atomic(path, bytes);
}

void prepare_output_dir(const std::string& dir, const std::string& finished) {
  namespace fs = std::filesystem;
  const std::string folder = "output folder " + quote(dir);
  std::error_code ec;
  if (!finished.empty() && fs::exists(fs::path(dir) / finished, ec) && !folder_writable(dir)) {
    return;  // a finished run, read back without writing
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error("cannot create " + folder + ": " + ec.message() + "; choose another --out");
  if (!fs::is_directory(dir, ec)) {
    throw Error(folder + " is not a folder; choose another --out");
  }
  // One probe per process (MPI ranks may prepare the same folder at once).
  const fs::path probe = fs::path(dir) / (".lfgen_write_probe." + std::to_string(getpid()));
  {
    std::ofstream out(probe, std::ios::binary | std::ios::trunc);
    out << "probe";
    if (!out.flush()) {
      throw Error("cannot write in " + folder + "; check its permissions or choose another --out");
    }
  }
  fs::remove(probe, ec);
}

void write_file_atomic(const std::string& path, const std::string& bytes) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) {
      throw Error("cannot write " + quote(path) + ": cannot create its folder (" + ec.message() +
                  "); check that the output folder is writable");
    }
  }
  const fs::path tmp = target.string() + ".tmp";
  auto fail = [&](const std::string& why) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw Error("cannot write " + quote(path) + ": " + why);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("check that the folder exists and is writable");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) fail("the write failed; is the disk full?");
    out.close();
    if (out.fail()) fail("the write failed; is the disk full?");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) fail(ec.message());
}

}  // namespace lfgen
