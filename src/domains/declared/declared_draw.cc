// declared_grid's drawing (lfgen render): a 2D grid from above, with the beams; a 3D grid as a
// top view and a side view.
#include <algorithm>

#include "domains/declared/declared_env.h"
#include "env/canvas.h"

namespace lfgen::domains::declared {

env::WorldBox DeclaredEnv::world_box() const {
  if (prog_->dyn->dims == 3) {
    // A top view (x, y) and, right of it, a side view (x, z), one cell apart.
    return {-0.5, -0.5, 2.0 * prog_->w + 1.5, std::max(prog_->h, prog_->depth) + 1.5};
  }
  return {0.0, 0.0, prog_->w + 2.0, prog_->h + 2.0};
}

void DeclaredEnv::draw_3d(env::Canvas& canvas) const {
  const env::Color grid_line{0.8, 0.8, 0.8}, bounds{0.3, 0.3, 0.3}, agent{0.1, 0.3, 0.85},
      ink{0.2, 0.2, 0.2};
  const double side = prog_->w + 1.0;  // the side view's x offset
  for (int x = 0; x < prog_->w; ++x) {
    for (int y = 0; y < prog_->h; ++y) canvas.stroke_rect(x, y, 1, 1, grid_line);
    for (int z = 0; z < prog_->depth; ++z) canvas.stroke_rect(side + x, z, 1, 1, grid_line);
  }
  canvas.stroke_rect(0, 0, prog_->w, prog_->h, bounds, 2.0);
  canvas.stroke_rect(side, 0, prog_->w, prog_->depth, bounds, 2.0);
  auto box = [&](const Body& b, double half, const oomdp::DeclaredEntity& e) {
    const env::Color c{e.color[0], e.color[1], e.color[2], e.occupies ? 1.0 : 0.75};
    if (e.shape == "circle") {
      canvas.fill_circle(b.p[0] + 0.5, b.p[1] + 0.5, half, c);
      canvas.fill_circle(side + b.p[0] + 0.5, b.p[2] + 0.5, half, c);
    } else {
      canvas.fill_rect(b.p[0] + 0.5 - half, b.p[1] + 0.5 - half, 2 * half, 2 * half, c);
      canvas.fill_rect(side + b.p[0] + 0.5 - half, b.p[2] + 0.5 - half, 2 * half, 2 * half, c);
    }
  };
  for (int u = 0; u < prog_->cells; ++u) {
    const Body b = prog_->body_at(u);
    if (grid_[b.cell] >= 2) box(b, 0.4, prog_->dyn->entities[grid_[b.cell] - 2]);
  }
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    if (bodies_[i].cell < 0) continue;  // removed
    box(bodies_[i], i == static_cast<std::size_t>(held_) ? 0.3 : 0.35,
        prog_->dyn->entities[prog_->body_entity[i]]);
  }
  const Body& a = bodies_[0];
  canvas.fill_circle(a.p[0] + 0.5, a.p[1] + 0.5, 0.22, agent);
  canvas.fill_circle(side + a.p[0] + 0.5, a.p[2] + 0.5, 0.22, agent);
  const double top = std::max(prog_->h, prog_->depth) + 0.4;
  canvas.text(0, top, "top (x right, y up)", ink, 13.0);
  canvas.text(side, top, "side (x right, z up)", ink, 13.0);
}

void DeclaredEnv::draw(env::Canvas& canvas, bool beams) const {
  if (prog_->dyn->dims == 3) {
    draw_3d(canvas);
    return;
  }
  const env::Color wall{0.35, 0.35, 0.38}, grid_line{0.85, 0.85, 0.85}, agent{0.1, 0.3, 0.85},
      beam{0.9, 0.2, 0.2, 0.6};
  const bool border = !prog_->dyn->border.empty();
  for (int y = 0; y < prog_->h + 2; ++y) {
    for (int x = 0; x < prog_->w + 2; ++x) {
      const int kind = grid_[y * prog_->stride + x];
      if (kind == 0) {
        canvas.stroke_rect(x, y, 1, 1, grid_line);
      } else if (kind == oomdp::kKindBorder) {
        if (border) canvas.fill_rect(x, y, 1, 1, wall);
      } else {
        const oomdp::DeclaredEntity& e = prog_->dyn->entities[kind - 2];
        const env::Color c{e.color[0], e.color[1], e.color[2]};
        if (e.shape == "circle") {
          canvas.fill_circle(x + 0.5, y + 0.5, 0.42, c);
        } else {
          canvas.fill_rect(x + 0.1, y + 0.1, 0.8, 0.8, c);
        }
      }
    }
  }
  for (std::size_t i = 1; i < bodies_.size(); ++i) {
    if (bodies_[i].cell < 0) continue;  // removed
    const oomdp::DeclaredEntity& e = prog_->dyn->entities[prog_->body_entity[i]];
    const env::Color c{e.color[0], e.color[1], e.color[2], 0.75};
    canvas.fill_circle(bodies_[i].p[0] + 1.5, bodies_[i].p[1] + 1.5, 0.3, c);
  }
  const double cx = bodies_[0].p[0] + 1.5, cy = bodies_[0].p[1] + 1.5;
  if (beams && prog_->dyn->beams > 0) {
    DeclaredEnv copy = *this;  // beams may be stale; a copy keeps draw() const
    if (!copy.beams_valid_) copy.cast_beams();
    const int spread = 8 / prog_->dyn->beams;
    for (int i = 0; i < prog_->dyn->beams; ++i) {
      const int d = (2 * heading_ + spread * i) & 7;
      const int c = copy.beam_cell_[d];
      canvas.line(cx, cy, c % prog_->stride + 0.5, c / prog_->stride + 0.5, beam,
                  i == 0 ? 2.5 : 1.2);
    }
  }
  canvas.fill_circle(cx, cy, 0.35, agent);
  if (prog_->dyn->headings) {
    canvas.line(cx, cy, cx + 0.45 * kDx[2 * heading_], cy + 0.45 * kDy[2 * heading_],
                env::Color{1, 1, 1}, 3.0);
  }
}

}  // namespace lfgen::domains::declared
