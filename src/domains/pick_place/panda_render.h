// A perspective picture of the panda_pick_place scene by MuJoCo's own renderer, offscreen: an
// OpenGL context from EGL on Mesa's surfaceless platform (software rendering, no display or
// GPU needed), made once per process. Where no such context can be made (a build without EGL,
// or a machine without Mesa's EGL driver), render_scene says why and `lfgen render` shows the
// cairo views alone.
#pragma once

#include <string>
#include <vector>

struct mjModel_;
typedef struct mjModel_ mjModel;  // NOLINT: MuJoCo's own spelling
struct mjData_;
typedef struct mjData_ mjData;  // NOLINT

namespace lfgen::domains::pick_place {

// Renders `d` (not changed) from a fixed camera looking at the workspace into `rgb`
// (width_px x height_px x 3, rows top to bottom); the size is clipped to the model's offscreen
// buffer (1600 x 1200) with the aspect kept, and written back. Returns false and sets `why`
// when no OpenGL context is available. Thread-safe (calls are serialised); slow (software GL):
// for pictures, not for training.
bool render_scene(const mjModel* m, const mjData* d, int& width_px, int& height_px,
                  std::vector<unsigned char>& rgb, std::string* why);

}  // namespace lfgen::domains::pick_place
