#include "env/canvas.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include <cairo.h>

#include "base/error.h"
#include "base/files.h"
#include "base/quote.h"

namespace lfgen::env {

struct Canvas::Impl {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  double x0 = 0, y1 = 0, scale = 1;
  // World -> pixel (y upwards in the world, downwards in the picture).
  double px(double x) const { return (x - x0) * scale; }
  double py(double y) const { return (y1 - y) * scale; }
  void set(Color c) const { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }
};

Canvas::Canvas(int width_px, double x0, double y0, double x1, double y1)
    : impl_(std::make_unique<Impl>()) {
  LFGEN_CHECK(width_px > 0 && x1 > x0 && y1 > y0);
  impl_->x0 = x0;
  impl_->y1 = y1;
  impl_->scale = width_px / (x1 - x0);
  const int height_px = std::max(1, static_cast<int>(std::lround((y1 - y0) * impl_->scale)));
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_source_rgb(impl_->cr, 1, 1, 1);
  cairo_paint(impl_->cr);
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

void Canvas::fill_rect(double x, double y, double w, double h, Color c) {
  impl_->set(c);
  cairo_rectangle(impl_->cr, impl_->px(x), impl_->py(y + h), w * impl_->scale, h * impl_->scale);
  cairo_fill(impl_->cr);
}

void Canvas::stroke_rect(double x, double y, double w, double h, Color c, double line_px) {
  impl_->set(c);
  cairo_set_line_width(impl_->cr, line_px);
  cairo_rectangle(impl_->cr, impl_->px(x), impl_->py(y + h), w * impl_->scale, h * impl_->scale);
  cairo_stroke(impl_->cr);
}

void Canvas::fill_circle(double cx, double cy, double radius, Color c) {
  impl_->set(c);
  cairo_new_path(impl_->cr);
  cairo_arc(impl_->cr, impl_->px(cx), impl_->py(cy), radius * impl_->scale, 0, 2 * M_PI);
  cairo_fill(impl_->cr);
}

void Canvas::line(double x0, double y0, double x1, double y1, Color c, double line_px) {
  impl_->set(c);
  cairo_set_line_width(impl_->cr, line_px);
  cairo_set_line_cap(impl_->cr, CAIRO_LINE_CAP_ROUND);
  cairo_move_to(impl_->cr, impl_->px(x0), impl_->py(y0));
  cairo_line_to(impl_->cr, impl_->px(x1), impl_->py(y1));
  cairo_stroke(impl_->cr);
}

void Canvas::text(double x, double y, const std::string& s, Color c, double size_px) {
  impl_->set(c);
  cairo_select_font_face(impl_->cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(impl_->cr, size_px);
  cairo_move_to(impl_->cr, impl_->px(x), impl_->py(y));
  cairo_show_text(impl_->cr, s.c_str());
}

void Canvas::image(double x, double y, double w, double h, const unsigned char* rgb, int width_px,
                   int height_px) {
  LFGEN_CHECK(width_px > 0 && height_px > 0 && w > 0 && h > 0);
  cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px);
  const int stride = cairo_image_surface_get_stride(img);
  unsigned char* data = cairo_image_surface_get_data(img);
  cairo_surface_flush(img);
  for (int r = 0; r < height_px; ++r) {
    auto* row = reinterpret_cast<std::uint32_t*>(data + std::ptrdiff_t(r) * stride);
    for (int c = 0; c < width_px; ++c) {
      const unsigned char* p = rgb + 3 * (std::ptrdiff_t(r) * width_px + c);
      row[c] = (std::uint32_t(p[0]) << 16) | (std::uint32_t(p[1]) << 8) | std::uint32_t(p[2]);
    }
  }
  cairo_surface_mark_dirty(img);
  cairo_save(impl_->cr);
  cairo_translate(impl_->cr, impl_->px(x), impl_->py(y + h));
  cairo_scale(impl_->cr, w * impl_->scale / width_px, h * impl_->scale / height_px);
  cairo_set_source_surface(impl_->cr, img, 0, 0);
  cairo_paint(impl_->cr);
  cairo_restore(impl_->cr);
  cairo_surface_destroy(img);
}

double Canvas::pixels_per_unit() const {
  return impl_->scale;
}

int Canvas::width_px() const {
  return cairo_image_surface_get_width(impl_->surface);
}

int Canvas::height_px() const {
  return cairo_image_surface_get_height(impl_->surface);
}

void Canvas::read_rgb(std::span<unsigned char> rgb) const {
  const int w = width_px(), h = height_px();
  LFGEN_CHECK(rgb.size() == std::size_t(w) * h * 3);
  cairo_surface_flush(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  for (int r = 0; r < h; ++r) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + std::ptrdiff_t(r) * stride);
    for (int c = 0; c < w; ++c) {
      // ARGB32 is premultiplied; the canvas is painted opaque white first, so alpha is 255.
      const std::uint32_t p = row[c];
      unsigned char* out = rgb.data() + 3 * (std::ptrdiff_t(r) * w + c);
      out[0] = static_cast<unsigned char>((p >> 16) & 0xFF);
      out[1] = static_cast<unsigned char>((p >> 8) & 0xFF);
      out[2] = static_cast<unsigned char>(p & 0xFF);
    }
  }
}

void Canvas::write_png(const std::string& path) const {
  cairo_surface_flush(impl_->surface);
  // Encoded in memory, then written as every other output is (a temporary file renamed into
  // place), so that a failed write leaves an existing picture whole.
  std::string png;
  const cairo_status_t status = cairo_surface_write_to_png_stream(
      impl_->surface,
      [](void* closure, const unsigned char* data, unsigned int length) {
        static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
        return CAIRO_STATUS_SUCCESS;
      },
      &png);
  if (status != CAIRO_STATUS_SUCCESS) {
    throw Error("cannot write picture " + quote(path) + ": " + cairo_status_to_string(status));
  }
  // Unlike the run files, a picture's folder is not made: a mistyped -o is an error.
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec)) {
    throw Error("cannot write picture " + quote(path) +
                ": its folder does not exist (check that the folder exists and is writable)");
  }
  write_file_atomic(path, png);
}

}  // namespace lfgen::env
