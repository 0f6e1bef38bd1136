// Canvas: the few drawing primitives that envs use to render themselves (lfgen render), backed
// by cairo in canvas.cc so that cairo stays out of env headers. Coordinates are in the env's
// own units (metres or cells); the canvas maps a world box onto the picture, y upwards.
#pragma once

#include <memory>
#include <span>
#include <string>

namespace lfgen::env {

struct Color {
  double r = 0, g = 0, b = 0, a = 1;
};

class Canvas {
 public:
  // A picture of `width_px` pixels wide showing the world box [x0, x1] x [y0, y1].
  Canvas(int width_px, double x0, double y0, double x1, double y1);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  void fill_rect(double x, double y, double w, double h, Color c);
  void stroke_rect(double x, double y, double w, double h, Color c, double line_px = 1.0);
  void fill_circle(double cx, double cy, double radius, Color c);
  void line(double x0, double y0, double x1, double y1, Color c, double line_px = 1.0);
  // Text at a world position, `size_px` pixels high.
  void text(double x, double y, const std::string& s, Color c, double size_px = 12.0);
  // An RGB picture (width_px x height_px, rows top to bottom, 3 bytes a pixel) stretched over
  // the world rectangle [x, x + w] x [y, y + h].
  void image(double x, double y, double w, double h, const unsigned char* rgb, int width_px,
             int height_px);
  // Picture pixels per world unit: the resolution at which to make a picture for image().
  double pixels_per_unit() const;
  // The picture's size in pixels.
  int width_px() const;
  int height_px() const;
  // Copies the picture into `rgb` (height_px x width_px x 3 bytes, rows top to bottom, R G B
  // a pixel); LFGEN_CHECKs that `rgb` has exactly that size.
  void read_rgb(std::span<unsigned char> rgb) const;
  // Writes a PNG as every output is written (base/files.h: a temporary file renamed into
  // place, so that a failed write leaves an existing file whole); throws lfgen::Error naming
  // the file when it cannot be written or its folder does not exist.
  void write_png(const std::string& path) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lfgen::env
