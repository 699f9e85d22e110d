// Headless rendering: EGL surfaceless context + MuJoCo offscreen buffer + ffmpeg through a pipe.
#include "cpwalk/mujoco/video_renderer.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "cpwalk/core/check.hpp"

extern char** environ;

namespace cpwalk::mujoco {
namespace {

// ---------------------------------------------------------------- EGL --------------------------

const char* egl_error_name(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CURRENT_SURFACE:
      return "EGL_BAD_CURRENT_SURFACE";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_NATIVE_PIXMAP:
      return "EGL_BAD_NATIVE_PIXMAP";
    case EGL_BAD_NATIVE_WINDOW:
      return "EGL_BAD_NATIVE_WINDOW";
    case EGL_CONTEXT_LOST:
      return "EGL_CONTEXT_LOST";
    default:
      return "unknown EGL error";
  }
}

[[noreturn]] void egl_fail(const std::string& what) {
  std::ostringstream os;
  const EGLint e = eglGetError();
  os << "rendering requested but no EGL context could be created: " << what << " ("
     << egl_error_name(e) << ", 0x" << std::hex << e << ")";
  throw ConfigError(os.str());
}

// One EGL display per process, initialised on first use and terminated with the last renderer
// (eglTerminate is not reference-counted, so renderers share it).
struct SharedDisplay {
  std::mutex mutex;
  EGLDisplay display = EGL_NO_DISPLAY;
  int users = 0;
};
SharedDisplay& shared_display() {
  static SharedDisplay d;
  return d;
}

EGLDisplay acquire_display() {
  SharedDisplay& s = shared_display();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.users == 0) {
    EGLDisplay dpy = EGL_NO_DISPLAY;
    const char* client_ext = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (client_ext && std::strstr(client_ext, "EGL_MESA_platform_surfaceless") &&
        get_platform_display)
      dpy = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    bool ok = false;
    if (dpy != EGL_NO_DISPLAY) ok = eglInitialize(dpy, nullptr, nullptr) == EGL_TRUE;
    if (!ok) {  // no Mesa surfaceless platform: whatever the default display is
      dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
      if (dpy == EGL_NO_DISPLAY) egl_fail("eglGetDisplay found no display");
      if (eglInitialize(dpy, nullptr, nullptr) != EGL_TRUE) egl_fail("eglInitialize failed");
    }
    s.display = dpy;
  }
  ++s.users;
  return s.display;
}

void release_display() {
  SharedDisplay& s = shared_display();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (s.users > 0 && --s.users == 0) {
    eglTerminate(s.display);
    s.display = EGL_NO_DISPLAY;
  }
}

// ---------------------------------------------------------------- processes --------------------

std::string make_log_file(int& fd) {
  std::string path = (std::filesystem::temp_directory_path() / "cpwalk_ffmpeg_XXXXXX.log").string();
  fd = ::mkstemps(path.data(), 4);
  if (fd < 0) throw std::runtime_error("cannot create a log file for ffmpeg: " + path);
  ::fcntl(fd, F_SETFD, FD_CLOEXEC);
  return path;
}

std::string log_tail(const std::string& path, std::size_t max_chars = 2000) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string s = ss.str();
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  if (s.size() > max_chars) s = "..." + s.substr(s.size() - max_chars);
  return s.empty() ? std::string("(no output)") : s;
}

/// Starts argv[0] (PATH searched) with stdin from `stdin_fd` (-1: /dev/null) and stdout/stderr to
/// `log_fd`. Returns the pid, or -1 with `err` set to errno when the program cannot be started.
pid_t spawn(const std::vector<std::string>& argv, int stdin_fd, int log_fd, int& err) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (stdin_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, stdin_fd, 0);
  else
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, log_fd, 1);
  posix_spawn_file_actions_adddup2(&fa, log_fd, 2);
  pid_t pid = -1;
  err = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  return err == 0 ? pid : -1;
}

/// Waits for `pid`; returns a description of a failure, or "" for exit status 0.
std::string wait_status(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::string("waitpid failed: ") + std::strerror(errno);
  }
  if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == 0) return "";
    return "exit status " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "abnormal termination";
}

/// Writes all of `n` bytes; false on a broken pipe or another error (SIGPIPE is blocked in this
/// thread for the call and a pending one is consumed, so a dead ffmpeg does not kill the process).
bool write_all(int fd, const unsigned char* p, std::size_t n) {
  sigset_t pipe_set, old_set;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old_set);
  bool ok = true;
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  if (!ok) {
    sigset_t pending;
    sigpending(&pending);
    if (sigismember(&pending, SIGPIPE)) {
      const timespec zero{0, 0};
      sigtimedwait(&pipe_set, nullptr, &zero);
    }
  }
  pthread_sigmask(SIG_SETMASK, &old_set, nullptr);
  return ok;
}

/// An ffmpeg reading raw frames from a pipe.
struct FfmpegPipe {
  pid_t pid = -1;
  int fd = -1;
  std::string log_path;
  std::string output;

  void start(const std::string& exe, const std::vector<std::string>& args, const std::string& out) {
    std::vector<std::string> argv{exe};
    argv.insert(argv.end(), args.begin(), args.end());
    int log_fd = -1;
    log_path = make_log_file(log_fd);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      ::close(log_fd);
      throw std::runtime_error(std::string("cannot create a pipe to ffmpeg: ") +
                               std::strerror(errno));
    }
    int err = 0;
    pid = spawn(argv, fds[0], log_fd, err);
    ::close(fds[0]);
    ::close(log_fd);
    if (pid < 0) {
      ::close(fds[1]);
      std::filesystem::remove(log_path);
      throw ConfigError("cannot start ffmpeg '" + exe + "': " + std::strerror(err) +
                        " (VideoSettings::ffmpeg)");
    }
    fd = fds[1];
    output = out;
  }
  bool running() const { return pid > 0; }
  /// Closes the pipe and waits; returns the failure ("" on success) and removes the log.
  std::string finish() {
    if (fd >= 0) ::close(fd);
    fd = -1;
    std::string failure;
    if (pid > 0) {
      failure = wait_status(pid);
      if (!failure.empty()) failure += ": " + log_tail(log_path);
    }
    pid = -1;
    if (!log_path.empty()) {
      std::error_code ec;
      std::filesystem::remove(log_path, ec);
      log_path.clear();
    }
    return failure;
  }
};

void check_ffmpeg_runs(const std::string& exe) {
  int log_fd = -1;
  const std::string log = make_log_file(log_fd);
  int err = 0;
  const pid_t pid = spawn({exe, "-hide_banner", "-version"}, -1, log_fd, err);
  ::close(log_fd);
  std::string failure;
  if (pid < 0)
    failure = std::strerror(err);
  else if (const std::string st = wait_status(pid); !st.empty())
    failure = "'" + exe + " -version' failed with " + st + ": " + log_tail(log, 500);
  std::error_code ec;
  std::filesystem::remove(log, ec);
  if (!failure.empty())
    throw ConfigError("cannot start ffmpeg '" + exe + "': " + failure +
                      " (VideoSettings::ffmpeg; install ffmpeg or give its path)");
}

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

// ---------------------------------------------------------------- markers ----------------------

struct Rgba {
  float r, g, b, a;
};
constexpr Rgba kLeftSole{0.15f, 0.35f, 0.95f, 1.0f};
constexpr Rgba kRightSole{0.95f, 0.22f, 0.18f, 1.0f};
constexpr Rgba kNextSole{1.0f, 0.85f, 0.1f, 1.0f};
constexpr Rgba kCom{0.1f, 0.8f, 0.2f, 1.0f};
constexpr Rgba kCapturePoint{0.9f, 0.1f, 0.9f, 1.0f};
constexpr Rgba kZmp{1.0f, 0.55f, 0.0f, 1.0f};
constexpr Rgba kZmpRef{0.0f, 0.85f, 0.9f, 1.0f};

}  // namespace

// ---------------------------------------------------------------- Impl -------------------------

struct VideoRenderer::Impl {
  const mjModel* model = nullptr;
  VideoSettings settings;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  bool have_display = false;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext con;
  bool have_scene = false, have_con = false;
  int track_body = -1;  // -1: whole-model CoM

  std::vector<unsigned char> raw;    // bottom-up, as read from OpenGL
  std::vector<unsigned char> frame;  // top-down
  FfmpegPipe video;
  int frames = 0;
  double render_ms_sum = 0;
  int renders = 0;

  // Contact sheet: half-size thumbnails of frames 0, s, 2s, ... (stride s doubled whenever the
  // slots are full) plus the latest frame, so memory stays bounded for any video length.
  int thumb_w = 0, thumb_h = 0;
  std::vector<std::vector<unsigned char>> slots;
  std::vector<int> slot_frame;
  int slot_count = 0, stride = 1;
  std::vector<unsigned char> latest;
  int latest_frame = -1;

  void make_current() {
    if (eglGetCurrentContext() != context &&
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
      throw std::runtime_error(std::string("eglMakeCurrent failed: ") +
                               egl_error_name(eglGetError()));
  }

  void create_context() {
    display = acquire_display();
    have_display = true;
    const EGLint attribs[] = {EGL_SURFACE_TYPE,
                              EGL_PBUFFER_BIT,
                              EGL_RENDERABLE_TYPE,
                              EGL_OPENGL_BIT,
                              EGL_RED_SIZE,
                              8,
                              EGL_GREEN_SIZE,
                              8,
                              EGL_BLUE_SIZE,
                              8,
                              EGL_DEPTH_SIZE,
                              24,
                              EGL_NONE};
    const EGLint relaxed[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (eglChooseConfig(display, attribs, &config, 1, &n) != EGL_TRUE || n < 1)
      if (eglChooseConfig(display, relaxed, &config, 1, &n) != EGL_TRUE || n < 1)
        egl_fail("eglChooseConfig found no desktop-OpenGL config");
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) egl_fail("eglBindAPI(EGL_OPENGL_API) failed");
    context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
    if (context == EGL_NO_CONTEXT) egl_fail("eglCreateContext failed");
    if (eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) != EGL_TRUE)
      egl_fail("eglMakeCurrent without a surface failed (EGL_KHR_surfaceless_context missing?)");
    if (glGetString(GL_VERSION) == nullptr)
      egl_fail("the OpenGL context does not answer glGetString(GL_VERSION)");
  }

  void create_mujoco_context() {
    // The offscreen buffer takes its size from the model's visual settings: a copy with ours.
    mjModel* sized = mj_copyModel(nullptr, model);
    if (!sized) throw std::runtime_error("mj_copyModel failed");
    sized->vis.global.offwidth = settings.width;
    sized->vis.global.offheight = settings.height;
    sized->vis.quality.offsamples = settings.multisamples;
    sized->vis.quality.shadowsize = settings.shadow_size;
    mjr_defaultContext(&con);
    mjr_makeContext(sized, &con, mjFONTSCALE_50);
    mj_deleteModel(sized);
    have_con = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    if (con.currentBuffer != mjFB_OFFSCREEN)
      throw std::runtime_error("MuJoCo's offscreen framebuffer is not available");
    mjv_defaultScene(&scene);
    mjv_makeScene(model, &scene, model->ngeom + model->nsite + 2000 + settings.max_markers);
    have_scene = true;
    scene.flags[mjRND_SHADOW] = settings.shadows ? 1 : 0;
    scene.flags[mjRND_REFLECTION] = settings.reflections ? 1 : 0;
    mjv_defaultOption(&option);
  }

  void set_up_camera() {
    mjv_defaultCamera(&camera);
    if (!settings.camera.empty()) {
      const int id = mj_name2id(model, mjOBJ_CAMERA, settings.camera.c_str());
      if (id < 0) {
        std::string names;
        for (int i = 0; i < model->ncam; ++i) {
          const char* nm = mj_id2name(model, mjOBJ_CAMERA, i);
          if (!names.empty()) names += ", ";
          if (nm && *nm)
            names += nm;
          else
            names.append("#").append(std::to_string(i));
        }
        fail_field("VideoSettings::camera", "'" + settings.camera + "'",
                   "a camera of the model (" + (names.empty() ? "it has none" : names) +
                       ") or empty for the tracking free camera");
      }
      camera.type = mjCAMERA_FIXED;
      camera.fixedcamid = id;
    } else {
      mjv_defaultFreeCamera(model, &camera);
      camera.type = mjCAMERA_FREE;
      camera.distance = settings.distance;
      camera.azimuth = settings.azimuth;
      camera.elevation = settings.elevation;
      track_body = settings.track_body.empty()
                       ? -1
                       : mj_name2id(model, mjOBJ_BODY, settings.track_body.c_str());
    }
  }

  void add_geom(int type, const mjtNum size[3], const mjtNum pos[3], const mjtNum mat[9],
                const Rgba& c) {
    if (scene.ngeom >= scene.maxgeom) return;
    mjvGeom* g = scene.geoms + scene.ngeom;
    const float rgba[4] = {c.r, c.g, c.b, c.a};
    mjv_initGeom(g, type, size, pos, mat, rgba);
    g->category = mjCAT_DECOR;
    g->objtype = mjOBJ_UNKNOWN;
    g->objid = -1;
    g->emission = 0.3f;
    g->specular = 0.2f;
    g->transparent = c.a < 1.0f;
    ++scene.ngeom;
  }

  void add_sole(const FootstepMarker& f, const Markers& m, const Rgba& c, double lift) {
    const double cy = std::cos(f.pose.yaw), sy = std::sin(f.pose.yaw);
    const mjtNum mat[9] = {cy, -sy, 0, sy, cy, 0, 0, 0, 1};
    const mjtNum size[3] = {0.5 * m.sole_size.x(), 0.5 * m.sole_size.y(), 0.002};
    const mjtNum pos[3] = {f.pose.x, f.pose.y, m.ground_z + 0.002 + lift};
    add_geom(mjGEOM_BOX, size, pos, mat, c);
  }

  /// A disc on the floor, a thin pin and a ball on top at `height` (visible above the feet).
  void add_point(const Vec2& p, const Markers& m, const Rgba& c, double height) {
    const mjtNum eye[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    const mjtNum disc[3] = {0.03, 0.03, 0.0015};
    const mjtNum disc_pos[3] = {p.x(), p.y(), m.ground_z + 0.006};
    add_geom(mjGEOM_CYLINDER, disc, disc_pos, eye, c);
    const mjtNum pin[3] = {0.004, 0.004, 0.5 * height};
    const mjtNum pin_pos[3] = {p.x(), p.y(), m.ground_z + 0.5 * height};
    add_geom(mjGEOM_CYLINDER, pin, pin_pos, eye, c);
    const mjtNum ball[3] = {0.018, 0.018, 0.018};
    const mjtNum ball_pos[3] = {p.x(), p.y(), m.ground_z + height};
    add_geom(mjGEOM_SPHERE, ball, ball_pos, eye, c);
  }

  void add_markers(const Markers& m) {
    const int limit = std::min(scene.maxgeom, scene.ngeom + settings.max_markers);
    const int saved_max = scene.maxgeom;
    scene.maxgeom = limit;  // add_geom stops at the marker capacity
    // Points and the next footstep first, then the footsteps newest to oldest.
    if (m.com) add_point(*m.com, m, kCom, 0.16);
    if (m.capture_point) add_point(*m.capture_point, m, kCapturePoint, 0.13);
    if (m.zmp) add_point(*m.zmp, m, kZmp, 0.10);
    if (m.zmp_ref) add_point(*m.zmp_ref, m, kZmpRef, 0.07);
    if (m.next_footstep) add_sole(*m.next_footstep, m, kNextSole, 0.001);
    for (auto it = m.footsteps.rbegin(); it != m.footsteps.rend() && scene.ngeom < limit; ++it)
      add_sole(*it, m, it->left ? kLeftSole : kRightSole, 0.0);
    scene.maxgeom = saved_max;
  }

  void render(const mjData* d, const Markers& markers) {
    const auto t0 = std::chrono::steady_clock::now();
    make_current();
    if (camera.type == mjCAMERA_FREE) {
      const mjtNum* p = track_body >= 0 ? d->xpos + 3 * track_body : d->subtree_com;
      for (int i = 0; i < 3; ++i) camera.lookat[i] = p[i];
    }
    // mjv_updateScene only reads the state; its signature is not const-correct.
    mjv_updateScene(model, const_cast<mjData*>(d), &option, nullptr, &camera, mjCAT_ALL, &scene);
    add_markers(markers);
    const mjrRect viewport{0, 0, settings.width, settings.height};
    mjr_setBuffer(mjFB_OFFSCREEN, &con);
    mjr_render(viewport, &scene, &con);
    mjr_readPixels(raw.data(), nullptr, viewport, &con);
    const std::size_t row = 3 * static_cast<std::size_t>(settings.width);
    for (int y = 0; y < settings.height; ++y)
      std::memcpy(frame.data() + row * y, raw.data() + row * (settings.height - 1 - y), row);
    render_ms_sum +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ++renders;
  }

  void downscale(std::vector<unsigned char>& out) const {
    const int w = settings.width;
    for (int y = 0; y < thumb_h; ++y)
      for (int x = 0; x < thumb_w; ++x)
        for (int c = 0; c < 3; ++c) {
          const auto at = [&](int yy, int xx) {
            return static_cast<int>(frame[3 * (static_cast<std::size_t>(yy) * w + xx) + c]);
          };
          const int s = at(2 * y, 2 * x) + at(2 * y, 2 * x + 1) + at(2 * y + 1, 2 * x) +
                        at(2 * y + 1, 2 * x + 1);
          out[3 * (static_cast<std::size_t>(y) * thumb_w + x) + c] =
              static_cast<unsigned char>((s + 2) / 4);
        }
  }

  void keep_thumbnail(int index) {
    downscale(latest);
    latest_frame = index;
    if (index % stride != 0) return;
    if (slot_count == static_cast<int>(slots.size())) {
      int j = 0;
      for (int k = 0; k < slot_count; ++k)
        if ((slot_frame[k] / stride) % 2 == 0) {
          std::swap(slots[j], slots[k]);
          slot_frame[j++] = slot_frame[k];
        }
      slot_count = j;
      stride *= 2;
      if (index % stride != 0) return;
    }
    slots[slot_count] = latest;
    slot_frame[slot_count++] = index;
  }

  const std::vector<unsigned char>& nearest_thumbnail(int target) const {
    const std::vector<unsigned char>* best = &latest;
    int best_dist = std::abs(latest_frame - target);
    for (int k = 0; k < slot_count; ++k)
      if (std::abs(slot_frame[k] - target) < best_dist) {
        best_dist = std::abs(slot_frame[k] - target);
        best = &slots[k];
      }
    return *best;
  }

  std::pair<int, int> sheet_grid() const {
    const int n = settings.contact_sheet_frames;
    const int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n)) - 1e-9));
    const int rows = (n + cols - 1) / cols;
    return {cols, rows};
  }

  ~Impl() {
    if (video.running()) video.finish();
    if (context != EGL_NO_CONTEXT) {
      const bool current =
          eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context) == EGL_TRUE;
      if (have_con && current) mjr_freeContext(&con);
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    if (have_scene) mjv_freeScene(&scene);
    if (have_display) release_display();
  }
};

// ---------------------------------------------------------------- VideoRenderer ----------------

VideoRenderer::VideoRenderer(const mjModel* model, const VideoSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (!model) throw ConfigError("VideoRenderer: the model is null");
  require_int_range("VideoSettings::width", settings.width, 16, 8192);
  require_int_range("VideoSettings::height", settings.height, 16, 8192);
  if (settings.width % 2 != 0 || settings.height % 2 != 0)
    fail_field("VideoSettings::width x height",
               std::to_string(settings.width) + "x" + std::to_string(settings.height),
               "even sizes (H.264 with yuv420p)");
  require_range("VideoSettings::fps", settings.fps, 0.1, 1000.0);
  require_int_range("VideoSettings::contact_sheet_frames", settings.contact_sheet_frames, 1, 64);
  require_int_range("VideoSettings::max_markers", settings.max_markers, 0, 100000);
  require_int_range("VideoSettings::shadow_size", settings.shadow_size, 64, 16384);
  require_int_range("VideoSettings::multisamples", settings.multisamples, 0, 16);
  if (settings.camera.empty()) {
    require_positive("VideoSettings::distance", settings.distance);
    require_finite("VideoSettings::azimuth", settings.azimuth);
    require_range("VideoSettings::elevation", settings.elevation, -90.0, 90.0);
  }
  if (settings.ffmpeg.empty()) fail_field("VideoSettings::ffmpeg", "''", "an executable");
  Impl& s = *impl_;
  s.model = model;
  s.settings = settings;
  s.set_up_camera();
  check_ffmpeg_runs(settings.ffmpeg);
  s.create_context();
  s.create_mujoco_context();
  const std::size_t n = 3 * static_cast<std::size_t>(settings.width) * settings.height;
  s.raw.assign(n, 0);
  s.frame.assign(n, 0);
  s.thumb_w = settings.width / 2;
  s.thumb_h = settings.height / 2;
  const std::size_t tn = 3 * static_cast<std::size_t>(s.thumb_w) * s.thumb_h;
  const int nslots = std::max(16, 4 * settings.contact_sheet_frames);
  s.slots.assign(nslots, std::vector<unsigned char>(tn, 0));
  s.slot_frame.assign(nslots, 0);
  s.latest.assign(tn, 0);
}

VideoRenderer::~VideoRenderer() = default;

void VideoRenderer::open(const std::string& mp4_path) {
  Impl& s = *impl_;
  if (s.video.running())
    throw std::logic_error("VideoRenderer::open: '" + s.video.output + "' is still open");
  const VideoSettings& v = s.settings;
  s.video.start(v.ffmpeg, {"-y",         "-hide_banner",
                           "-loglevel",  "error",
                           "-f",         "rawvideo",
                           "-pix_fmt",   "rgb24",
                           "-s",         std::to_string(v.width) + "x" + std::to_string(v.height),
                           "-r",         format_number(v.fps),
                           "-i",         "-",
                           "-an",        "-pix_fmt",
                           "yuv420p",    "-c:v",
                           "libx264",    "-preset",
                           "veryfast",   "-crf",
                           "23",         "-movflags",
                           "+faststart", mp4_path},
                mp4_path);
  s.frames = 0;
  s.slot_count = 0;
  s.stride = 1;
  s.latest_frame = -1;
}

void VideoRenderer::render(const mjData* data, const Markers& markers) {
  if (!data) throw std::invalid_argument("VideoRenderer::render: data is null");
  impl_->render(data, markers);
}

void VideoRenderer::add_frame(const mjData* data, const Markers& markers) {
  Impl& s = *impl_;
  if (!s.video.running()) throw std::logic_error("VideoRenderer::add_frame: no video is open");
  render(data, markers);
  if (!write_all(s.video.fd, s.frame.data(), s.frame.size())) {
    const std::string err = std::strerror(errno);
    const std::string out = s.video.output;
    const std::string failure = s.video.finish();
    throw std::runtime_error("ffmpeg stopped accepting frames for '" + out + "' (" + err +
                             "): " + (failure.empty() ? "exited normally" : failure));
  }
  s.keep_thumbnail(s.frames);
  ++s.frames;
}

void VideoRenderer::close() {
  Impl& s = *impl_;
  if (!s.video.running()) return;
  const std::string out = s.video.output;
  const std::string failure = s.video.finish();
  if (!failure.empty())
    throw std::runtime_error("ffmpeg failed writing '" + out + "' (" + failure + ")");
}

void VideoRenderer::write_contact_sheet(const std::string& png_path) {
  Impl& s = *impl_;
  if (s.latest_frame < 0)
    throw std::runtime_error("VideoRenderer::write_contact_sheet: no frame was added");
  const int n = s.settings.contact_sheet_frames;
  const auto [cols, rows] = s.sheet_grid();
  const int W = cols * s.thumb_w, H = rows * s.thumb_h;
  std::vector<unsigned char> sheet(3 * static_cast<std::size_t>(W) * H, 40);
  const int last = s.latest_frame;
  for (int k = 0; k < n; ++k) {
    const int target =
        n == 1 ? last / 2 : static_cast<int>(std::lround(static_cast<double>(k) * last / (n - 1)));
    const auto& t = s.nearest_thumbnail(target);
    const int ox = (k % cols) * s.thumb_w, oy = (k / cols) * s.thumb_h;
    const std::size_t row = 3 * static_cast<std::size_t>(s.thumb_w);
    for (int y = 0; y < s.thumb_h; ++y)
      std::memcpy(sheet.data() + 3 * ((static_cast<std::size_t>(oy) + y) * W + ox),
                  t.data() + row * y, row);
  }
  FfmpegPipe p;
  p.start(s.settings.ffmpeg, {"-y",        "-hide_banner",
                              "-loglevel", "error",
                              "-f",        "rawvideo",
                              "-pix_fmt",  "rgb24",
                              "-s",        std::to_string(W) + "x" + std::to_string(H),
                              "-i",        "-",
                              "-frames:v", "1",
                              "-f",        "image2",
                              "-update",   "1",
                              "-c:v",      "png",
                              png_path},
          png_path);
  const bool ok = write_all(p.fd, sheet.data(), sheet.size());
  const std::string failure = p.finish();
  if (!ok || !failure.empty())
    throw std::runtime_error("ffmpeg failed writing the contact sheet '" + png_path + "' (" +
                             (failure.empty() ? "broken pipe" : failure) + ")");
}

const std::vector<unsigned char>& VideoRenderer::frame() const { return impl_->frame; }

std::pair<int, int> VideoRenderer::contact_sheet_size() const {
  const auto [cols, rows] = impl_->sheet_grid();
  return {cols * impl_->thumb_w, rows * impl_->thumb_h};
}

bool VideoRenderer::is_open() const { return impl_->video.running(); }
int VideoRenderer::frames_written() const { return impl_->frames; }
double VideoRenderer::mean_render_ms() const {
  return impl_->renders > 0 ? impl_->render_ms_sum / impl_->renders : 0.0;
}
const VideoSettings& VideoRenderer::settings() const { return impl_->settings; }

}  // namespace cpwalk::mujoco
