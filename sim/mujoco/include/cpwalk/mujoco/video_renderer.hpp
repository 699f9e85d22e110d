#pragma once
/// @file
/// @brief Headless video of a MuJoCo simulation: an EGL surfaceless OpenGL context (Mesa llvmpipe
/// on a machine without display or GPU), MuJoCo's offscreen renderer, walking markers drawn on
/// the floor (footsteps, CoM projection, capture point, ZMP), frames piped as raw RGB to ffmpeg
/// (H.264 MP4), and a PNG contact sheet of frames evenly spaced over the video.
///
/// See docs/video.md. Not part of the control loop: it allocates at construction and open(), and
/// reuses its buffers for every frame. One renderer per thread (its EGL context is made current
/// on the calling thread).

#include <mujoco/mujoco.h>

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cpwalk/core/types.hpp"

namespace cpwalk::mujoco {

/// @brief Settings of VideoRenderer: image size, camera, encoder and rendering quality.
struct VideoSettings {
  int width = 640;   ///< px, even (H.264 with yuv420p)
  int height = 360;  ///< px, even
  double fps = 25;   ///< frames per second of the MP4 (the caller adds frames at this rate)
  /** @brief Name of a camera of the model; empty: a free camera whose look-at point follows
   *  `track_body` (or the whole model's CoM when there is no such body), at the fixed
   *  distance / azimuth / elevation below. */
  std::string camera = "";
  std::string track_body = "pelvis";  ///< body followed by the free camera
  double distance = 2.5;              ///< m, free camera
  double azimuth = 90.0;     ///< deg, free camera (90: looking along +y, a side view of +x walking)
  double elevation = -20.0;  ///< deg, free camera (negative: looking down)
  std::string ffmpeg = "ffmpeg";  ///< executable (searched in PATH when it has no '/')
  int contact_sheet_frames = 6;   ///< frames tiled in write_contact_sheet (1..64)
  // Quality against cost on llvmpipe (docs/video.md has the measured costs).
  bool shadows = true;       ///< MuJoCo shadow mapping (one extra depth pass per light)
  int shadow_size = 1024;    ///< px, shadow map (MuJoCo's default 4096 costs ~25 ms a frame here)
  bool reflections = false;  ///< reflective floor, when the model's material asks for it
  int multisamples = 2;      ///< MSAA samples of the offscreen buffer (0: none)
  int max_markers = 256;     ///< capacity for marker geoms (footsteps beyond it: oldest dropped)
};

/// @brief A sole on the floor: its centre and yaw (world), which foot.
struct FootstepMarker {
  Pose2 pose;        ///< sole centre (m) and yaw (rad), world
  bool left = true;  ///< left foot (drawn blue; right: red)
};

/// @brief What is drawn on the floor on top of the model. Colours (docs/video.md): left soles blue,
/// right soles red, the planned next footstep yellow, CoM projection green, capture point magenta,
/// measured ZMP orange, ZMP reference cyan. An empty optional is not drawn.
struct Markers {
  std::vector<FootstepMarker> footsteps;        ///< placed footsteps (oldest first)
  std::optional<FootstepMarker> next_footstep;  ///< planned next footstep
  std::optional<Vec2> com;                      ///< CoM ground projection (m, world)
  std::optional<Vec2> capture_point;            ///< m, world
  std::optional<Vec2> zmp;                      ///< measured ZMP / CoP (m, world)
  std::optional<Vec2> zmp_ref;                  ///< ZMP reference (m, world)
  Vec2 sole_size{0.16, 0.072};                  ///< m, length × width of a sole
  double ground_z = 0.0;                        ///< m, height of the floor

  /// @brief Removes every marker (sole_size and ground_z are kept).
  void clear() {
    footsteps.clear();
    next_footstep.reset();
    com.reset();
    capture_point.reset();
    zmp.reset();
    zmp_ref.reset();
  }
};

/// @brief Renders frames of a MuJoCo simulation with markers and encodes them (see the file
/// comment).
class VideoRenderer {
 public:
  /// @brief Creates the EGL context and MuJoCo's rendering context for `model` (kept by pointer: it
  /// must outlive the renderer), and checks that `settings.ffmpeg` runs. Throws cpwalk::ConfigError
  /// for bad settings, an unknown camera, no EGL context ("no EGL context could be created: <egl
  /// error>"), or an ffmpeg that cannot be started.
  VideoRenderer(const mjModel* model, const VideoSettings& settings = {});
  ~VideoRenderer();  ///< Finishes an open video and frees the rendering contexts.
  VideoRenderer(const VideoRenderer&) = delete;             ///< Not copyable.
  VideoRenderer& operator=(const VideoRenderer&) = delete;  ///< Not copyable.

  /// @brief Starts ffmpeg writing `mp4_path` (overwritten). Throws cpwalk::ConfigError when ffmpeg
  /// cannot be started, std::logic_error when a video is already open. Clears the frames kept for
  /// the contact sheet.
  void open(const std::string& mp4_path);
  /// @brief Renders the current state of `data` with `markers` and appends the frame to the video.
  /// Throws std::runtime_error when ffmpeg has stopped accepting frames.
  void add_frame(const mjData* data, const Markers& markers);
  /// @brief Finishes the video: closes the pipe, waits for ffmpeg, checks its exit status (throws
  /// std::runtime_error with the end of ffmpeg's log on failure). No-op when nothing is open.
  void close();
  /// @brief PNG of `contact_sheet_frames` frames evenly spaced over the frames added since open(),
  /// tiled in rows of ceil(sqrt(n)) frames of half size each (contact_sheet_size()). Encoded by
  /// ffmpeg. Throws std::runtime_error when no frame was added or ffmpeg fails.
  void write_contact_sheet(const std::string& png_path);

  /// @brief Renders into frame() without writing to the video (add_frame = render + write).
  void render(const mjData* data, const Markers& markers);
  /// @brief The last rendered frame: width × height × 3 bytes, RGB, rows top to bottom.
  const std::vector<unsigned char>& frame() const;
  /// @brief Width and height (px) of the contact sheet.
  std::pair<int, int> contact_sheet_size() const;

  bool is_open() const;        ///< A video is open (between open() and close()).
  int frames_written() const;  ///< Frames added since open().
  /** @brief Mean wall time (ms) of render() (scene update, OpenGL rendering, read-back) so far. */
  double mean_render_ms() const;
  /// @brief The settings in use.
  const VideoSettings& settings() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cpwalk::mujoco
