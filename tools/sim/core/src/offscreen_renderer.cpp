#include "quadmpc/sim/offscreen_renderer.hpp"

#ifdef QUADMPC_SIM_HAVE_RENDER
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>
#endif

#include <algorithm>
#include <cstring>

namespace quadmpc::sim {

#ifdef QUADMPC_SIM_HAVE_RENDER

bool offscreen_rendering_built() {
  return true;
}

namespace {
const char* egl_error_text() {
  switch (eglGetError()) {
    case EGL_NOT_INITIALIZED:
      return "EGL not initialized";
    case EGL_BAD_CONFIG:
      return "bad config";
    case EGL_BAD_MATCH:
      return "bad match";
    case EGL_BAD_ALLOC:
      return "out of resources";
    default:
      return "EGL error";
  }
}
}  // namespace

struct OffscreenRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::unique_ptr<RobotScene> scene;
  mjrContext gl;
  bool gl_made = false;

  ~Impl() {
    if (gl_made) mjr_freeContext(&gl);
    scene.reset();
    if (context != EGL_NO_CONTEXT) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    if (display != EGL_NO_DISPLAY) eglTerminate(display);
  }

  RgbImage draw(const mjvCamera& camera, const SceneState* state, const RenderView& view,
                const std::string& caption);
};

OffscreenRenderer::OffscreenRenderer(const mjModel& model, int max_width, int max_height,
                                     const std::vector<std::string>& feet)
    : impl_(std::make_unique<Impl>()) {
  // Surfaceless: no window system, no pbuffer; MuJoCo renders into its own framebuffer object.
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) throw RenderError("EGL has no eglGetPlatformDisplayEXT");
  impl_->display =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY || !eglInitialize(impl_->display, nullptr, nullptr)) {
    impl_->display = EGL_NO_DISPLAY;
    throw RenderError("cannot open a surfaceless EGL display (Mesa's EGL is needed)");
  }
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(impl_->display, attributes, &config, 1, &count) || count < 1) {
    throw RenderError(std::string("no EGL config for desktop OpenGL: ") + egl_error_text());
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw RenderError("EGL cannot bind desktop OpenGL");
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (impl_->context == EGL_NO_CONTEXT) {
    throw RenderError(std::string("cannot create an OpenGL context: ") + egl_error_text());
  }
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    throw RenderError(std::string("cannot make the OpenGL context current: ") + egl_error_text());
  }
  impl_->scene =
      std::make_unique<RobotScene>(model, feet, std::max(max_width, 1), std::max(max_height, 1));
  mjr_defaultContext(&impl_->gl);
  // Video frames (720 lines) get a larger caption font than small test pictures.
  mjr_makeContext(&impl_->scene->model(), &impl_->gl,
                  max_height >= 600 ? mjFONTSCALE_150 : mjFONTSCALE_100);
  impl_->gl_made = true;
  mjr_setBuffer(mjFB_OFFSCREEN, &impl_->gl);
  if (impl_->gl.currentBuffer != mjFB_OFFSCREEN) throw RenderError("no offscreen buffer");
}

OffscreenRenderer::~OffscreenRenderer() = default;

RgbImage OffscreenRenderer::render(const mjData& data, int target_body, const RenderView& view) {
  impl_->scene->pose(data);
  CameraAim aim{view.distance, view.azimuth, view.elevation,
                Eigen::Vector3d(data.xpos + 3 * target_body)};
  return impl_->draw(free_camera(aim), nullptr, view, {});
}

RgbImage OffscreenRenderer::render(const SceneState& state, const RenderView& view,
                                   const std::string& caption) {
  impl_->scene->pose(state);
  CameraAim aim{view.distance, view.azimuth, view.elevation, impl_->scene->base_position()};
  return impl_->draw(free_camera(aim), &state, view, caption);
}

RgbImage OffscreenRenderer::Impl::draw(const mjvCamera& camera, const SceneState* state,
                                       const RenderView& view, const std::string& caption) {
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context);
  RgbImage image;
  image.width = std::min(view.width, gl.offWidth);
  image.height = std::min(view.height, gl.offHeight);
  const mjrRect viewport = {0, 0, image.width, image.height};
  draw_scene(scene->update(camera, state), gl, viewport, caption);
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(image.width * image.height * 3));
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &gl);
  image.pixels.resize(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(image.pixels.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(image.height - 1 - y) * row, row);
  }
  return image;
}

void write_png(const std::string& path, const RgbImage& image) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  if (!png_image_write_to_file(&png, path.c_str(), 0, image.pixels.data(), 0, nullptr)) {
    throw std::runtime_error("cannot write '" + path + "': " + png.message);
  }
}

#else

bool offscreen_rendering_built() {
  return false;
}

struct OffscreenRenderer::Impl {};

OffscreenRenderer::OffscreenRenderer(const mjModel&, int, int, const std::vector<std::string>&) {
  throw RenderError("this build has no offscreen rendering (EGL or libpng were not found)");
}
OffscreenRenderer::~OffscreenRenderer() = default;
RgbImage OffscreenRenderer::render(const mjData&, int, const RenderView&) {
  return {};
}
RgbImage OffscreenRenderer::render(const SceneState&, const RenderView&, const std::string&) {
  return {};
}
void write_png(const std::string& path, const RgbImage&) {
  throw std::runtime_error("cannot write '" + path + "': this build has no libpng");
}

#endif

}  // namespace quadmpc::sim
