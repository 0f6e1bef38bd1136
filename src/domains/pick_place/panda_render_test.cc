// MuJoCo's offscreen picture of the scene: a picture of the asked size (or the buffer's) that
// shows something; skipped, saying why, where no OpenGL context can be made.
#include "domains/pick_place/panda_render.h"

#include <set>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "domains/pick_place/panda_model.h"

namespace lfgen::domains::pick_place {
namespace {

TEST(PandaRender, DrawsTheScene) {
  const PandaModel& p = panda_model(2);
  mjData* d = mj_makeData(p.model);
  mj_forward(p.model, d);
  int w = 320, h = 240;
  std::vector<unsigned char> rgb;
  std::string why;
  const bool ok = render_scene(p.model, d, w, h, rgb, &why);
  mj_deleteData(d);
  if (!ok) GTEST_SKIP() << "no offscreen OpenGL here: " << why;
  EXPECT_EQ(w, 320);
  EXPECT_EQ(h, 240);
  ASSERT_EQ(rgb.size(), 320u * 240u * 3u);
  std::set<int> colours;
  for (std::size_t i = 0; i < rgb.size(); i += 3 * 97) {
    colours.insert(rgb[i] << 16 | rgb[i + 1] << 8 | rgb[i + 2]);
  }
  EXPECT_GT(colours.size(), 20u) << "a picture, not a blank";
  // A request larger than the offscreen buffer (1600 x 1200) shrinks, keeping the aspect.
  d = mj_makeData(p.model);
  w = 3200;
  h = 1200;
  ASSERT_TRUE(render_scene(p.model, d, w, h, rgb, &why)) << why;
  mj_deleteData(d);
  EXPECT_EQ(w, 1600);
  EXPECT_EQ(h, 600);
}

}  // namespace
}  // namespace lfgen::domains::pick_place
