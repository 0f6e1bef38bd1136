// Video files from RGB frames, written by Debian's ffmpeg (scripts/install-deps.sh installs it)
// through a pipe: H.264 MP4 for .mp4, a GIF with one palette made from the frames for .gif.
#pragma once

#include <cstdio>
#include <span>
#include <string>

namespace lfgen::cli {

class VideoWriter {
 public:
  // Starts ffmpeg writing `path` (.mp4 or .gif, else lfgen::Error) at `fps` frames a second from
  // frames of width_px x height_px. The file appears only when finish() succeeds (ffmpeg writes
  // PATH.partial, renamed then), so a failed or cut-off run leaves an older file as it was.
  // lfgen::Error when ffmpeg is not installed, naming the package.
  VideoWriter(const std::string& path, int width_px, int height_px, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // One frame: height_px rows of width_px x 3 bytes (R, G, B), top to bottom.
  void add(std::span<const unsigned char> rgb);
  // Closes the pipe, checks ffmpeg's exit status and moves the file into place.
  void finish();

  // Whether a path names a video this writer can make (.mp4, .gif).
  static bool is_video_path(const std::string& path);

 private:
  std::string path_, partial_;
  std::size_t frame_bytes_ = 0;
  int frames_ = 0;
  std::FILE* pipe_ = nullptr;
};

}  // namespace lfgen::cli
