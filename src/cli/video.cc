#include "cli/video.h"

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "base/error.h"
#include "base/quote.h"

namespace lfgen::cli {
namespace {

std::string extension(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

// ffmpeg on PATH, or an empty string.
std::string find_ffmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / "ffmpeg";
    if (::access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

// A shell word: the text in single quotes.
std::string shell_word(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

}  // namespace

bool VideoWriter::is_video_path(const std::string& path) {
  const std::string e = extension(path);
  return e == ".mp4" || e == ".gif";
}

VideoWriter::VideoWriter(const std::string& path, int width_px, int height_px, int fps)
    : path_(path), partial_(path + ".partial") {
  if (!is_video_path(path)) {
    throw Error("video " + quote(path) + ": give a file ending in .mp4 or .gif");
  }
  const std::string ffmpeg = find_ffmpeg();
  if (ffmpeg.empty()) {
    throw Error(
        "videos need ffmpeg, which is not on PATH: install Debian's package ffmpeg "
        "(scripts/install-deps.sh does)");
  }
  frame_bytes_ = std::size_t(width_px) * height_px * 3;
  const bool gif = extension(path) == ".gif";
  // MP4: H.264 in yuv420p (what players expect), which needs even sizes: pad by a pixel.
  const std::string filter = gif ? "split[a][b];[a]palettegen=stats_mode=diff[p];[b][p]paletteuse"
                                 : "pad=ceil(iw/2)*2:ceil(ih/2)*2";
  const std::string codec = gif ? "-f gif" : "-c:v libx264 -pix_fmt yuv420p -f mp4";
  const std::string cmd = shell_word(ffmpeg) + " -loglevel error -nostdin -y -f rawvideo" +
                          " -pix_fmt rgb24 -s " + std::to_string(width_px) + "x" +
                          std::to_string(height_px) + " -r " + std::to_string(fps) + " -i - -vf " +
                          shell_word(filter) + " " + codec + " " + shell_word(partial_);
  // A write to an ffmpeg that stopped is an error to report (exit 2), not a SIGPIPE death.
  std::signal(SIGPIPE, SIG_IGN);
  pipe_ = ::popen(cmd.c_str(), "w");
  if (pipe_ == nullptr) throw Error("cannot start ffmpeg for " + quote(path));
}

VideoWriter::~VideoWriter() {
  if (pipe_ != nullptr) {
    ::pclose(pipe_);
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
  }
}

void VideoWriter::add(std::span<const unsigned char> rgb) {
  LFGEN_CHECK(pipe_ != nullptr && rgb.size() == frame_bytes_);
  if (std::fwrite(rgb.data(), 1, rgb.size(), pipe_) != rgb.size()) {
    throw Error("ffmpeg stopped taking frames for " + quote(path_) + " (see its message above)");
  }
  ++frames_;
}

void VideoWriter::finish() {
  LFGEN_CHECK(pipe_ != nullptr);
  const int status = ::pclose(pipe_);
  pipe_ = nullptr;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || frames_ == 0) {
    std::error_code ec;
    std::filesystem::remove(partial_, ec);
    throw Error("ffmpeg could not write " + quote(path_) + " (" + std::to_string(frames_) +
                " frames; see its message above)");
  }
  std::filesystem::rename(partial_, path_);
}

}  // namespace lfgen::cli
