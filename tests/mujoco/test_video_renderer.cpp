// Headless rendering: one second of video of a small falling model with markers, checked with
// ffprobe; the contact sheet's PNG header; pixel variance; failure messages.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "cpwalk/core/check.hpp"
#include "cpwalk/mujoco/video_renderer.hpp"

namespace fs = std::filesystem;
using cpwalk::mujoco::FootstepMarker;
using cpwalk::mujoco::Markers;
using cpwalk::mujoco::VideoRenderer;
using cpwalk::mujoco::VideoSettings;

namespace {

// A checkered floor, a free "pelvis" box thrown forward with two legs, a falling ball, a camera.
constexpr const char* kModelXml = R"(
<mujoco model="video_test">
  <option timestep="0.002"/>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5"
             width="256" height="256"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="5 5 0.1" material="grid"/>
    <camera name="side" pos="0.5 -3 1.2" xyaxes="1 0 0 0 0.35 1"/>
    <body name="pelvis" pos="0 0 0.9">
      <freejoint/>
      <geom type="box" size="0.08 0.12 0.06" rgba="0.8 0.8 0.8 1"/>
      <geom type="capsule" fromto="0 0.07 0 0 0.07 -0.5" size="0.03" rgba="0.7 0.7 0.6 1"/>
      <geom type="capsule" fromto="0 -0.07 0 0 -0.07 -0.5" size="0.03" rgba="0.7 0.7 0.6 1"/>
    </body>
    <body name="ball" pos="0.4 0.3 1.5">
      <freejoint/>
      <geom type="sphere" size="0.08" rgba="0.9 0.6 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
)";

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// One directory per process: ctest runs the tests of this file in parallel processes.
fs::path work_dir() {
  const fs::path dir = fs::path(CPWALK_BINARY_DIR) / "test_video_renderer" /
                       std::to_string(static_cast<long>(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::unique_ptr<mjModel, ModelDeleter> load_model() {
  const fs::path xml = work_dir() / "video_test.xml";
  std::ofstream(xml) << kModelXml;
  char err[1000] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, err, sizeof(err));
  EXPECT_NE(m, nullptr) << err;
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  pclose(p);
  return out;
}

// Walking-like markers moving with time t (s).
Markers markers_at(double t) {
  Markers m;
  for (int i = 0; i < 6; ++i)
    m.footsteps.push_back({{0.2 * i, i % 2 == 0 ? 0.075 : -0.075, 0.05 * i}, i % 2 == 0});
  m.next_footstep = FootstepMarker{{1.2, 0.075, 0.3}, true};
  m.com = cpwalk::Vec2(0.5 * t, 0.02);
  m.capture_point = cpwalk::Vec2(0.5 * t + 0.1, 0.04);
  m.zmp = cpwalk::Vec2(0.5 * t - 0.05, -0.03);
  m.zmp_ref = cpwalk::Vec2(0.5 * t - 0.02, -0.05);
  return m;
}

double variance(const std::vector<unsigned char>& px) {
  double sum = 0, sum2 = 0;
  for (unsigned char v : px) {
    sum += v;
    sum2 += static_cast<double>(v) * v;
  }
  const double n = static_cast<double>(px.size());
  return sum2 / n - (sum / n) * (sum / n);
}

}  // namespace

TEST(VideoRenderer, RendersOneSecondWithMarkersToMp4AndContactSheet) {
  auto model = load_model();
  ASSERT_TRUE(model);
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  data->qvel[0] = 0.6;  // the pelvis is thrown forward (+x) and falls
  data->qvel[5] = 1.5;  // and spins about z
  mj_forward(model.get(), data.get());

  VideoSettings vs;  // 640 × 360, 25 fps, tracking free camera on "pelvis"
  VideoRenderer r(model.get(), vs);
  const fs::path mp4 = work_dir() / "one_second.mp4";
  const fs::path png = work_dir() / "one_second_sheet.png";
  fs::remove(mp4);
  fs::remove(png);
  r.open(mp4.string());
  EXPECT_TRUE(r.is_open());
  const int steps_per_frame = static_cast<int>(std::lround(1.0 / (vs.fps * model->opt.timestep)));
  for (int f = 0; f < 25; ++f) {
    r.add_frame(data.get(), markers_at(data->time));
    for (int k = 0; k < steps_per_frame; ++k) mj_step(model.get(), data.get());
  }
  EXPECT_EQ(r.frames_written(), 25);
  r.close();
  EXPECT_FALSE(r.is_open());
  std::cout << "mean render time " << r.mean_render_ms() << " ms per " << vs.width << "x"
            << vs.height << " frame\n";

  // The frame is not one colour.
  ASSERT_EQ(r.frame().size(), 3u * 640 * 360);
  EXPECT_GT(variance(r.frame()), 50.0);

  ASSERT_TRUE(fs::exists(mp4));
  EXPECT_GT(fs::file_size(mp4), 10000u);
  const std::string probe =
      run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
          "stream=width,height,nb_read_frames -of csv=p=0 '" +
          mp4.string() + "'");
  EXPECT_EQ(probe, "640,360,25\n");

  r.write_contact_sheet(png.string());
  ASSERT_TRUE(fs::exists(png));
  std::ifstream in(png, std::ios::binary);
  unsigned char header[24] = {};
  in.read(reinterpret_cast<char*>(header), sizeof(header));
  ASSERT_EQ(in.gcount(), 24);
  EXPECT_EQ(std::string(reinterpret_cast<char*>(header) + 1, 3), "PNG");
  EXPECT_EQ(std::string(reinterpret_cast<char*>(header) + 12, 4), "IHDR");
  const auto be32 = [&](int o) {
    return (header[o] << 24) | (header[o + 1] << 16) | (header[o + 2] << 8) | header[o + 3];
  };
  // 6 frames: 3 columns × 2 rows of half-size frames.
  EXPECT_EQ(be32(16), 960);
  EXPECT_EQ(be32(20), 360);
  EXPECT_EQ(r.contact_sheet_size(), std::make_pair(960, 360));
}

TEST(VideoRenderer, NamedCameraAndMarkersChangeTheImage) {
  auto model = load_model();
  ASSERT_TRUE(model);
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  VideoSettings vs;
  vs.camera = "side";
  vs.width = 320;
  vs.height = 180;
  VideoRenderer r(model.get(), vs);
  r.render(data.get(), Markers{});
  const std::vector<unsigned char> plain = r.frame();
  EXPECT_GT(variance(plain), 50.0);
  r.render(data.get(), markers_at(0.4));
  int changed = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) changed += plain[i] != r.frame()[i];
  EXPECT_GT(changed, 300);  // footsteps and points are visible
  EXPECT_THROW(r.write_contact_sheet((work_dir() / "none.png").string()), std::runtime_error);
}

TEST(VideoRenderer, BadFfmpegPathIsAClearConfigError) {
  auto model = load_model();
  ASSERT_TRUE(model);
  VideoSettings vs;
  vs.ffmpeg = "/nonexistent/bin/ffmpeg";
  try {
    VideoRenderer r(model.get(), vs);
    FAIL() << "no exception";
  } catch (const cpwalk::ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cannot start ffmpeg '/nonexistent/bin/ffmpeg'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  }
  vs.ffmpeg = "false";  // runs, but is not ffmpeg
  EXPECT_THROW(VideoRenderer(model.get(), vs), cpwalk::ConfigError);
}

TEST(VideoRenderer, BadSettingsAndCamera) {
  auto model = load_model();
  ASSERT_TRUE(model);
  VideoSettings vs;
  vs.camera = "nope";
  try {
    VideoRenderer r(model.get(), vs);
    FAIL() << "no exception";
  } catch (const cpwalk::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("side"), std::string::npos) << e.what();
  }
  vs = VideoSettings{};
  vs.width = 641;
  EXPECT_THROW(VideoRenderer(model.get(), vs), cpwalk::ConfigError);
  vs = VideoSettings{};
  vs.fps = 0;
  EXPECT_THROW(VideoRenderer(model.get(), vs), cpwalk::ConfigError);
}

TEST(VideoRenderer, UnwritableOutputFailsWithRuntimeError) {
  auto model = load_model();
  ASSERT_TRUE(model);
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(model.get()));
  mj_forward(model.get(), data.get());
  VideoSettings vs;
  vs.width = 64;
  vs.height = 64;
  VideoRenderer r(model.get(), vs);
  r.open("/nonexistent_dir/out.mp4");
  bool threw = false;
  try {
    for (int f = 0; f < 5; ++f) r.add_frame(data.get(), Markers{});
    r.close();
  } catch (const std::runtime_error& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find("ffmpeg"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(threw);
  EXPECT_FALSE(r.is_open());
}

// No EGL vendor (libglvnd pointed at a missing vendor file, in a fresh process): a ConfigError
// naming EGL, which the command-line tool turns into exit code 2.
TEST(VideoRendererDeathTest, NoEglContextIsAConfigError) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // re-executes: EGL not yet initialised
  auto model = load_model();
  ASSERT_TRUE(model);
  EXPECT_EXIT(
      {
        setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json", 1);
        try {
          VideoRenderer r(model.get(), VideoSettings{});
        } catch (const cpwalk::ConfigError& e) {
          std::fprintf(stderr, "%s\n", e.what());
          std::_Exit(2);
        }
        std::_Exit(0);
      },
      ::testing::ExitedWithCode(2),
      "rendering requested but no EGL context could be created: .*EGL_");
}
