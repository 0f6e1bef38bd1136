#include "domains/pick_place/panda_render.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <mujoco/mujoco.h>

#if LFGEN_HAVE_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

namespace lfgen::domains::pick_place {

#if LFGEN_HAVE_EGL
namespace {

// The process's offscreen GL context, made on first use and kept (like the shared models).
struct Gl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string error;
};

Gl make_gl() {
  Gl g;
  // Mesa's surfaceless platform needs neither a display server nor a GPU.
  auto platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform_display) {
    g.display = platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  EGLint major = 0, minor = 0;
  if (g.display == EGL_NO_DISPLAY || !eglInitialize(g.display, &major, &minor)) {
    g.error =
        "EGL could not open Mesa's surfaceless display (install libegl-mesa0 and "
        "libgl1-mesa-dri)";
    g.display = EGL_NO_DISPLAY;
    return g;
  }
  // EGL's default surface type is a window, which the surfaceless platform has none of.
  const EGLint attributes[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint configs = 0;
  if (!eglChooseConfig(g.display, attributes, &config, 1, &configs) || configs < 1 ||
      !eglBindAPI(EGL_OPENGL_API)) {
    g.error = "EGL has no OpenGL configuration with depth and stencil buffers";
    return g;
  }
  g.context = eglCreateContext(g.display, config, EGL_NO_CONTEXT, nullptr);
  if (g.context == EGL_NO_CONTEXT) g.error = "EGL could not create an OpenGL context";
  return g;
}

}  // namespace

bool render_scene(const mjModel* m, const mjData* d, int& width_px, int& height_px,
                  std::vector<unsigned char>& rgb, std::string* why) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  static const Gl gl = make_gl();
  if (gl.context == EGL_NO_CONTEXT) {
    if (why) *why = gl.error;
    return false;
  }
  if (!eglMakeCurrent(gl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, gl.context)) {
    if (why) *why = "EGL could not make its OpenGL context current";
    return false;
  }
  // Fit the request into the offscreen buffer, keeping its aspect.
  const double shrink = std::min({1.0, double(m->vis.global.offwidth) / std::max(1, width_px),
                                  double(m->vis.global.offheight) / std::max(1, height_px)});
  width_px = std::max(1, int(width_px * shrink));
  height_px = std::max(1, int(height_px * shrink));
  // mjv_updateScene takes a mutable mjData: give it a copy.
  mjData* copy = mj_makeData(m);
  mj_copyData(copy, m, d);
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  mjv_makeScene(m, &scene, 1000);
  mjr_makeContext(m, &context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  // From the front right, above: the arm on the left, the workspace in the middle.
  camera.type = mjCAMERA_FREE;
  camera.lookat[0] = -0.15;
  camera.lookat[1] = 0.0;
  camera.lookat[2] = 0.15;
  camera.distance = 1.5;
  camera.azimuth = 150.0;
  camera.elevation = -25.0;
  mjv_updateScene(m, copy, &option, nullptr, &camera, mjCAT_ALL, &scene);
  const mjrRect viewport = {0, 0, width_px, height_px};
  mjr_render(viewport, &scene, &context);
  std::vector<unsigned char> flipped(std::size_t(width_px) * height_px * 3);
  mjr_readPixels(flipped.data(), nullptr, viewport, &context);
  rgb.resize(flipped.size());
  const std::size_t row = std::size_t(width_px) * 3;
  for (int r = 0; r < height_px; ++r) {  // OpenGL's rows go bottom to top
    std::memcpy(rgb.data() + r * row, flipped.data() + (height_px - 1 - r) * row, row);
  }
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  mj_deleteData(copy);
  eglMakeCurrent(gl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  return true;
}

#else

bool render_scene(const mjModel*, const mjData*, int&, int&, std::vector<unsigned char>&,
                  std::string* why) {
  if (why) *why = "lfgen was built without EGL (install libegl-dev and rebuild)";
  return false;
}

#endif

}  // namespace lfgen::domains::pick_place
