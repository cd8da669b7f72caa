#include "quadmpc/sim/live_view.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <unistd.h>

#ifdef QUADMPC_SIM_HAVE_VIEW
#include <GLFW/glfw3.h>
#endif

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <mutex>
#include <thread>

#include "quadmpc/sim/caption.hpp"
#include "quadmpc/sim/robot_scene.hpp"
#include "quadmpc/sim/view_controls.hpp"

namespace quadmpc::sim {

#ifdef QUADMPC_SIM_HAVE_VIEW

bool live_view_built() {
  return true;
}

namespace {

constexpr const char* kFooter =
    "space: pause   F: follow   R: reset camera   drag: orbit   right drag: pan   scroll: zoom";
constexpr double kSpeedSmoothingS = 0.5;  // the caption's speed: a moving mean over about this

// GLFW reports its errors through a callback; the last one explains a failure.
thread_local std::string g_glfw_error;
void remember_glfw_error(int, const char* description) {
  g_glfw_error = description != nullptr ? description : "unknown GLFW error";
}

// The window must not compete with the physics loop, even on a machine whose cores are busy
// (software OpenGL costs the better part of a core at 30 Hz): SCHED_IDLE, below every normal
// thread including nice 19, set before the GL driver starts its own threads, which inherit it.
// The simulator's SCHED_FIFO, which threads would inherit too, is dropped with it.
void lower_this_thread() {
  sched_param idle{};
  if (pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle) != 0) {
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &idle);
    setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 19);
  }
}

bool have_display() {
  const char* x11 = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  return (x11 != nullptr && *x11 != '\0') || (wayland != nullptr && *wayland != '\0');
}

}  // namespace

struct LiveView::Impl {
  LiveViewOptions options;
  RobotScene scene;  // the view's thread's alone once it runs
  ViewControls controls;

  // The hand-over from the physics loop.
  std::mutex mutex;
  SceneState pending;
  Eigen::Vector3d pending_velocity = Eigen::Vector3d::Zero();
  bool fresh = false;
  double next_offer_t = 0.0;  // the physics loop's own

  // The view's thread's.
  SceneState shown;
  Eigen::Vector3d shown_velocity = Eigen::Vector3d::Zero();
  ControllerReport report;
  double speed = 0.0;
  bool dragging_left = false, dragging_right = false;
  double cursor_x = 0.0, cursor_y = 0.0;

  std::atomic<bool> quit{false};
  std::atomic<bool> closed{false};
  std::thread thread;

  Impl(const mjModel& model, LiveViewOptions o)
      : options(std::move(o)), scene(model, options.feet) {
    pending.qpos.assign(model.qpos0, model.qpos0 + model.nq);
    pending.foot_forces.assign(options.feet.size(), Eigen::Vector3d::Zero());
    shown = pending;
  }

  void run(std::promise<std::string>& opened);
  void draw(GLFWwindow* window, const mjrContext& gl);
  void take_newest();
  // The plan is in the daemon's odom frame, whose origin drifts from the world's with the
  // estimate: it is drawn shifted so that its knot 0 sits under the true trunk (horizontally).
  void placePlan() {
    shown.plan_base = report.plan_base;
    shown.plan_footholds = report.plan_footholds;
    if (shown.plan_base.empty()) return;
    Eigen::Vector3d shift = scene.base_position() - shown.plan_base.front();
    shift.z() = 0.0;
    for (auto& p : shown.plan_base) p += shift;
    for (auto& p : shown.plan_footholds) p += shift;
  }
};

void LiveView::Impl::take_newest() {
  const std::lock_guard<std::mutex> lock(mutex);
  if (!fresh) return;
  std::copy(pending.qpos.begin(), pending.qpos.end(), shown.qpos.begin());
  std::copy(pending.foot_forces.begin(), pending.foot_forces.end(), shown.foot_forces.begin());
  shown.t = pending.t;
  shown_velocity = pending_velocity;
  fresh = false;
}

void LiveView::Impl::draw(GLFWwindow* window, const mjrContext& gl) {
  if (!controls.paused()) {
    take_newest();
    if (options.controller) report = options.controller();
    shown.command = report.command;
    scene.pose(shown);
    placePlan();
    const Eigen::Quaterniond q(shown.qpos[3], shown.qpos[4], shown.qpos[5], shown.qpos[6]);
    const double alpha = std::min(1.0, 1.0 / (kSpeedSmoothingS * options.rate_hz));
    speed += alpha * (heading_speed(q.normalized(), shown_velocity) - speed);
  }
  controls.track(scene.base_position());
  CaptionFields fields;
  fields.t = shown.t;
  fields.phase = report.mode;
  fields.command = report.command;
  fields.speed = speed;
  fields.solver_rate_hz = report.solver_rate_hz;
  std::string caption = format_caption(fields);
  if (controls.paused()) caption += "   PAUSED";
  if (!controls.following()) caption += "   (not following)";
  int width = 0, height = 0;
  glfwGetFramebufferSize(window, &width, &height);
  const mjrRect viewport = {0, 0, width, height};
  draw_scene(scene.update(free_camera(controls.aim()), &shown), gl, viewport, caption, kFooter);
}

void LiveView::Impl::run(std::promise<std::string>& opened) {
  lower_this_thread();
  if (!have_display()) {
    opened.set_value("no display (DISPLAY is not set)");
    return;
  }
  glfwSetErrorCallback(remember_glfw_error);
  if (glfwInit() != GLFW_TRUE) {
    opened.set_value("cannot open the display: " + g_glfw_error);
    return;
  }
  glfwWindowHint(GLFW_SAMPLES, 0);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    opened.set_value("cannot open an OpenGL window: " + g_glfw_error);
    glfwTerminate();
    return;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  mjrContext gl;
  mjr_defaultContext(&gl);
  mjr_makeContext(&scene.model(), &gl, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_WINDOW, &gl);

  glfwSetWindowUserPointer(window, this);
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
    if (action != GLFW_PRESS) return;
    auto& self = *static_cast<Impl*>(glfwGetWindowUserPointer(w));
    if (key == GLFW_KEY_SPACE) self.controls.press(ViewKey::kPause);
    if (key == GLFW_KEY_F) self.controls.press(ViewKey::kFollow);
    if (key == GLFW_KEY_R) self.controls.press(ViewKey::kReset);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    auto& self = *static_cast<Impl*>(glfwGetWindowUserPointer(w));
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) self.dragging_left = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) self.dragging_right = down;
    glfwGetCursorPos(w, &self.cursor_x, &self.cursor_y);
  });
  glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
    auto& self = *static_cast<Impl*>(glfwGetWindowUserPointer(w));
    const double dx = x - self.cursor_x, dy = y - self.cursor_y;
    self.cursor_x = x;
    self.cursor_y = y;
    if (self.dragging_left) self.controls.orbit(dx, dy);
    if (self.dragging_right) self.controls.pan(dx, dy);
  });
  glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
    static_cast<Impl*>(glfwGetWindowUserPointer(w))->controls.zoom(dy);
  });
  opened.set_value({});

  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  const auto opened_at = Clock::now();
  auto next_frame = opened_at;
  long frames = 0;
  Clock::duration drawing{};
  while (!quit.load() && glfwWindowShouldClose(window) == GLFW_FALSE) {
    const auto start = Clock::now();
    draw(window, gl);
    glfwSwapBuffers(window);
    const auto end = Clock::now();
    ++frames;
    drawing += end - start;
    // At most half the time drawing: software OpenGL (no GPU) then draws fewer frames instead
    // of taking a whole core.
    next_frame = std::max({next_frame + period, end, end + (end - start)});
    // Input is handled while waiting for the next frame; quit is seen within one frame.
    for (auto now = Clock::now(); now < next_frame && !quit.load(); now = Clock::now()) {
      glfwWaitEventsTimeout(std::chrono::duration<double>(next_frame - now).count());
      if (glfwWindowShouldClose(window) == GLFW_TRUE) break;
    }
  }
  const double shown_s = std::chrono::duration<double>(Clock::now() - opened_at).count();
  if (frames > 0) {
    std::fprintf(
        stderr, "quadmpc-sim: the view drew %ld frames, %.1f a second, %.1f ms each\n", frames,
        static_cast<double>(frames) / shown_s,
        1e3 * std::chrono::duration<double>(drawing).count() / static_cast<double>(frames));
  }
  const bool by_user = !quit.load();
  mjr_freeContext(&gl);
  glfwDestroyWindow(window);
  glfwTerminate();
  if (by_user) {
    closed.store(true);
    std::fprintf(stderr,
                 "quadmpc-sim: the view was closed; the simulation runs on (SIGINT stops it)\n");
  }
}

LiveView::LiveView(const mjModel& model, LiveViewOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(options))) {
  std::promise<std::string> opened;
  std::future<std::string> result = opened.get_future();
  impl_->thread = std::thread([this, &opened] { impl_->run(opened); });
  const std::string failure = result.get();
  if (!failure.empty()) {
    impl_->thread.join();
    throw ViewUnavailable(failure);
  }
}

LiveView::~LiveView() {
  impl_->quit.store(true);
  impl_->thread.join();
}

void LiveView::offer(const mjData& data, const GroundTruth& truth) {
  Impl& v = *impl_;
  if (data.time < v.next_offer_t) return;
  std::unique_lock<std::mutex> lock(v.mutex, std::try_to_lock);
  if (!lock.owns_lock()) return;  // the view is reading: the next offer will do
  v.next_offer_t = data.time + 1.0 / v.options.rate_hz;
  std::copy(data.qpos, data.qpos + v.pending.qpos.size(), v.pending.qpos.begin());
  const std::size_t feet = std::min(truth.foot_forces.size(), v.pending.foot_forces.size());
  std::copy(truth.foot_forces.begin(), truth.foot_forces.begin() + static_cast<long>(feet),
            v.pending.foot_forces.begin());
  v.pending.t = data.time;
  v.pending_velocity = truth.linear_velocity;
  v.fresh = true;
}

bool LiveView::closed() const {
  return impl_->closed.load();
}

#else

bool live_view_built() {
  return false;
}

struct LiveView::Impl {};

LiveView::LiveView(const mjModel&, LiveViewOptions) {
  throw ViewUnavailable("this build has no window (GLFW was not found: Debian's libglfw3-dev)");
}
LiveView::~LiveView() = default;
void LiveView::offer(const mjData&, const GroundTruth&) {}
bool LiveView::closed() const {
  return true;
}

#endif

}  // namespace quadmpc::sim
