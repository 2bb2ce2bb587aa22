// Renderer regression: renders of the default scenario (`valve`) must stay
// byte-identical. Every case below renders a camera of the default scenario —
// whole frames, tracking windows, grayscale, motion blur, 1/4/8/16 anti-aliasing
// samples, lazy and eagerly built ray tables, and the backend's own
// RenderCamera (its seed and frame-index mixing) — and compares a 64-bit
// FNV-1a hash of the image bytes with tests/sim/data/render_golden.txt.
//
// The hashes were recorded with the renderer before it was split into parts
// (plugins/sim/render/); a speed or structure change must leave them alone.
// To change them on purpose (a deliberate change of what the renderer draws),
// regenerate and commit the file, saying why in the commit message:
//   VGRASP_WRITE_RENDER_GOLDEN=1 build/release/tests/sim_render_golden
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "facing_valve.h"
#include "renderer.h"
#include "sim_backend.h"
#include "test_util.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::sim {
namespace {

const char* const kGoldenFile = VGRASP_SOURCE_DIR "/tests/sim/data/render_golden.txt";
const char* const kCameras[] = {"head_left", "head_right", "wrist_left", "wrist_right"};

uint64_t Fnv1a(const Image& img) {
  uint64_t h = 1469598103934665603ull;
  auto mix = [&](uint64_t byte) { h = (h ^ byte) * 1099511628211ull; };
  for (int v : {img.width, img.height, img.channels, img.valid.x, img.valid.y, img.valid.width, img.valid.height})
    for (int k = 0; k < 4; ++k) mix((static_cast<uint32_t>(v) >> (8 * k)) & 0xff);
  const size_t n = static_cast<size_t>(img.width) * img.height * img.channels;
  const uint8_t* p = img.data();
  for (size_t i = 0; i < n; ++i) mix(p[i]);
  return h;
}

std::string Hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// The default scenario, optionally with the robot `distance_mm` in front of the
// valve looking down at it by `tilt_deg` (marks, handles and wheel in view).
SimBackend MakeBackend(double distance_mm, double tilt_deg) {
  Value doc = LoadDocument("valve", "scenarios");
  if (distance_mm > 0) {
    doc = WithRobotFacingValve(doc, distance_mm);
    Value robot = doc.At("robot");
    robot.Set("neck_q0_deg", Value::List({Value(0.0), Value(-tilt_deg)}));
    doc.Set("robot", robot);
  }
  return SimBackend(ParseSimScenario(doc), 0);
}

const CameraModel& Model(const SimScenario& s, const std::string& camera) {
  if (camera == "head_left") return *s.robot.head_left;
  if (camera == "head_right") return *s.robot.head_right;
  return *s.robot.wrist[camera == "wrist_left" ? 0 : 1].camera;
}

// Render options as the backend sets them from the scenario's `sim.render`.
RenderOptions ScenarioOptions(const SimScenario& s, uint64_t seed, uint64_t frame_index) {
  RenderOptions opt;
  opt.exposure = s.sim.render.exposure;
  opt.noise_sigma = s.sim.render.noise_sigma;
  opt.seed = seed;
  opt.frame_index = frame_index;
  return opt;
}

// A small camera motion during the exposure (motion blur's end pose).
Transform Moved(const Transform& T_world_cam) {
  Transform T = T_world_cam;
  T.linear() = T_world_cam.linear() * RotZ(0.008) * RotY(-0.012) * RotX(0.004);
  T.translation() += T_world_cam.linear() * Eigen::Vector3d(6, -3, 4);
  return T;
}

// Every case's name and hash, in a fixed order.
std::vector<std::pair<std::string, std::string>> RenderAllCases() {
  std::vector<std::pair<std::string, std::string>> out;
  struct State {
    const char* name;
    double distance_mm, tilt_deg;
  };
  const State states[] = {{"start", 0, 0}, {"near", 1400, 22}, {"close", 650, 35}};
  for (const State& st : states) {
    SimBackend sim = MakeBackend(st.distance_mm, st.tilt_deg);
    const SimScenario& s = sim.scenario();
    const Scene scene = sim.BuildScene();
    const int samples = s.sim.render.antialias_samples;
    for (const char* camera : kCameras) {
      const std::string tag = std::string(st.name) + "/" + camera + "/";
      const CameraModel& model = Model(s, camera);
      const Transform T_world_cam = sim.T_world_camera(camera);
      const auto lazy = RayTable::BuildLazy(model, samples);
      RenderOptions opt = ScenarioOptions(s, 7, 3);
      out.emplace_back(tag + "backend", Hex(Fnv1a(sim.RenderCamera(camera))));
      out.emplace_back(tag + "frame", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt))));
      // Tracking windows: one inside, one cut by the image's corner.
      opt.window = ImageRect{model.width() / 3, model.height() / 4, 181, 133};
      out.emplace_back(tag + "window", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt))));
      opt.window = ImageRect{model.width() - 90, -20, 200, 120};
      out.emplace_back(tag + "window_corner", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt))));
      opt.window = ImageRect{};
      opt.blur_steps = 3;
      const Transform T_end = Moved(T_world_cam);
      out.emplace_back(tag + "blur", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt, &T_end))));
      opt.window = ImageRect{model.width() / 2 - 64, model.height() / 2 - 48, 128, 96};
      out.emplace_back(tag + "blur_window", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt, &T_end))));
      opt = ScenarioOptions(s, 11, 40);
      opt.grayscale = true;
      out.emplace_back(tag + "gray", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt))));
      opt.grayscale = false;
      opt.antialias = false;
      out.emplace_back(tag + "no_aa", Hex(Fnv1a(Render(scene, *lazy, T_world_cam, opt))));
    }
    // The other sample counts and an eagerly built table (head_left only).
    const CameraModel& model = Model(s, "head_left");
    const Transform T_world_cam = sim.T_world_camera("head_left");
    const RenderOptions opt = ScenarioOptions(s, 5, 9);
    for (int n : {1, 8, 16}) {
      const auto table = RayTable::BuildLazy(model, n);
      out.emplace_back(std::string(st.name) + "/head_left/aa" + std::to_string(n),
                       Hex(Fnv1a(Render(scene, *table, T_world_cam, opt))));
    }
    const RayTable eager = RayTable::Build(model, samples);
    out.emplace_back(std::string(st.name) + "/head_left/eager", Hex(Fnv1a(Render(scene, eager, T_world_cam, opt))));
  }
  return out;
}

std::map<std::string, std::string> ReadGolden() {
  std::map<std::string, std::string> golden;
  std::ifstream f(kGoldenFile);
  std::string line;
  while (std::getline(f, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string name, hash;
    if (in >> name >> hash) golden[name] = hash;
  }
  return golden;
}

void WriteGolden(const std::vector<std::pair<std::string, std::string>>& cases) {
  std::ofstream f(kGoldenFile);
  f << "# FNV-1a 64 hashes of renders of the default scenario: tests/sim/test_render_golden.cpp.\n"
       "# Regenerate only for a deliberate change of the renderer's output, and say why in the\n"
       "# commit: VGRASP_WRITE_RENDER_GOLDEN=1 build/release/tests/sim_render_golden\n";
  for (const auto& [name, hash] : cases) f << name << " " << hash << "\n";
}

TEST(RenderGolden, DefaultScenarioRendersAreByteIdentical) {
  if (!::vgrasp::testing::LoadBuildPlugins({{"camera_model", "radial2"}, {"camera_model", "opencv"}}))
    GTEST_SKIP() << "camera_models plugin not built";
  const auto cases = RenderAllCases();
  if (std::getenv("VGRASP_WRITE_RENDER_GOLDEN")) {
    WriteGolden(cases);
    GTEST_SKIP() << "wrote " << cases.size() << " hashes to " << kGoldenFile;
  }
  const auto golden = ReadGolden();
  ASSERT_FALSE(golden.empty()) << "no hashes in " << kGoldenFile;
  EXPECT_EQ(golden.size(), cases.size()) << "cases added or removed: regenerate " << kGoldenFile;
  for (const auto& [name, hash] : cases) {
    auto it = golden.find(name);
    if (it == golden.end()) {
      ADD_FAILURE() << name << ": not in " << kGoldenFile;
      continue;
    }
    EXPECT_EQ(it->second, hash) << name << ": the render changed";
  }
}

}  // namespace
}  // namespace vgrasp::sim
