// Simulator-rendered stereo pairs of a rectangle mark, shared by the perception
// tests (tests/perception/test_sim_renders.cpp) and the perception benchmark
// (tests/benchmarks/bench_perception.cpp). Rendering: plugins/sim's renderer (ray
// cast through the camera models, box-filter anti-aliasing at edges, Lambertian
// shading, Gaussian sensor noise); cameras: the camera_models plugin's radial2
// with the chapter's Table 1 values and the eq. 47 rig. Link vgrasp_sim.
#pragma once

#include <opencv2/core.hpp>

#include <array>
#include <memory>
#include <string>

#include "perception/image_conditions.h"
#include "perception/perception_fixtures.h"
#include "renderer.h"
#include "scene.h"
#include "vgrasp/perception/features.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp::testing {

// A private registry with the perception and camera_models plugins of this
// build, loaded once per process (kept alive to exit: plugins stay mapped).
inline Registry& PerceptionRegistry() {
  static Registry* r = [] {
    auto* x = new Registry();
    x->LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/perception.so");
    x->LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/camera_models.so");
    return x;
  }();
  return *r;
}

// `reg` must have the camera_models plugin loaded.
inline std::unique_ptr<CameraModel> Radial2(Registry& reg, double kx, double ky, double u0, double v0, double ku,
                                            double kv) {
  Value p = Value::Map();
  p.Set("kx", kx), p.Set("ky", ky), p.Set("u0", u0), p.Set("v0", v0), p.Set("ku", ku), p.Set("kv", kv);
  p.Set("width", 768), p.Set("height", 576);
  return reg.Create<CameraModel>("radial2", p);
}

// 16 sub-samples at edges: the closest the renderer gets to a sensor's
// continuous pixel integration (4 quantises edge coverage to fifths).
constexpr int kAaSamples = 16;

struct SimRig {
  explicit SimRig(Registry& reg)
      : left(Radial2(reg, 1082.3, 1067.8, 324.6, 248.3, 4.2180e-7, 3.6959e-7)),
        right(Radial2(reg, 1252.2, 1242.3, 335.0, 292.0, 3.4849e-7, 3.6927e-7)),
        T_rl(ChapterTRightLeft()),
        table_l(sim::RayTable::Build(*left, kAaSamples)),
        table_r(sim::RayTable::Build(*right, kAaSamples)) {}
  std::unique_ptr<CameraModel> left, right;
  Transform T_rl;
  sim::RayTable table_l, table_r;
};

struct SimPair {
  Image left_img, right_img;
  cv::Mat left, right;  // views of the images (BGR)
};

// World = left camera frame. The mark (red, matte) on a board 2 mm behind it, a
// textured wall 600 mm behind the mark, clutter around it (kept outside the board).
inline sim::Scene MarkScene(const Transform& T, double w, double h) {
  sim::Scene s;
  s.light.direction_to_light_in_world = Eigen::Vector3d(0.3, -0.5, -1.0);
  s.light.ambient = 0.45;
  s.light.diffuse = 0.55;
  s.background = {0.2f, 0.2f, 0.22f};
  const double z = T.translation().z();
  s.AddRect("wall", MakeTransform(Eigen::Matrix3d::Identity(), {0, 0, z + 600}), 4 * z, 4 * z,
            sim::Material::Noise({0.55f, 0.55f, 0.5f}, 60, 0.3f));
  Transform Tb = T;
  Tb.translation() += T.linear().col(2) * 2.0;  // z points away from the camera
  s.AddRect("board", Tb, 0.85 * w, 0.85 * h, sim::Material::Noise({0.72f, 0.72f, 0.68f}, 25, 0.15f));
  s.AddRect("mark", T, w / 2, h / 2, sim::Material::Solid({0.75f, 0.1f, 0.1f}));
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  s.AddDisc("green", MakeTransform(I, {-0.26 * z, -0.22 * z, z}), 0.03 * z, sim::Material::Solid({0.1f, 0.6f, 0.15f}));
  s.AddSphere("blue", MakeTransform(I, {0.33 * z, 0.2 * z, z}), 0.03 * z, sim::Material::Solid({0.15f, 0.3f, 0.75f}));
  s.AddBox("grey", MakeTransform(I, {-0.22 * z, 0.24 * z, z}), {0.1 * z, 0.03 * z, 0.03 * z},
           sim::Material::Solid({0.3f, 0.3f, 0.3f}));
  return s;
}

// T = T_left_rect; noise σ in grey levels; the seed selects the noise pattern.
inline SimPair RenderSimPair(const SimRig& rig, const Transform& T, double w, double h, double noise,
                             unsigned seed) {
  const sim::Scene scene = MarkScene(T, w, h);
  sim::RenderOptions o;
  o.noise_sigma = noise;
  o.seed = seed;
  o.frame_index = 0;
  SimPair p;
  p.left_img = sim::Render(scene, rig.table_l, Transform::Identity(), o);
  o.frame_index = 1;
  p.right_img = sim::Render(scene, rig.table_r, rig.T_rl.inverse(), o);
  p.left = cv::Mat(p.left_img.height, p.left_img.width, CV_8UC3, p.left_img.data());
  p.right = cv::Mat(p.right_img.height, p.right_img.width, CV_8UC3, p.right_img.data());
  return p;
}

// The same pair under other imaging conditions (image_conditions.h): lighting =
// the renderer's exposure; the colour cast multiplies every albedo and the
// background (an illuminant of that colour); motion blur = the camera moving
// along its x axis during the exposure, centred on the pose, by the distance
// that moves the mark `motion_blur_px` in the left image (21 steps); the
// occluding strip and the second red disc are the independent renderer's
// (independent_renderer.cpp, SceneLayers), as scene primitives.
inline SimPair RenderSimPair(const SimRig& rig, const Transform& T, double w, double h, const ImageConditions& c,
                             unsigned seed) {
  sim::Scene scene = MarkScene(T, w, h);
  const Eigen::Vector3f cast = c.cast_rgb.cast<float>();
  const double m = std::min(w, h);
  if (c.second_red_object)
    scene.AddDisc("red_disc", T * MakeTransform(Eigen::Matrix3d::Identity(), {0, h / 2 + 0.45 * m, -0.5}), 0.3 * m,
                  sim::Material::Solid({0.75f, 0.1f, 0.1f}));
  if (c.occluded_side_fraction > 0)
    scene.AddRect("occluder", T * MakeTransform(Eigen::Matrix3d::Identity(), {0, -h / 2, -1.0}),
                  c.occluded_side_fraction * w / 2, 0.12 * h, sim::Material::Solid({0.45f, 0.45f, 0.45f}));
  for (sim::Primitive& p : scene.primitives()) {
    p.material.albedo = p.material.albedo.cwiseProduct(cast);
    p.material.albedo2 = p.material.albedo2.cwiseProduct(cast);
  }
  scene.background = scene.background.cwiseProduct(cast);
  sim::RenderOptions o;
  o.noise_sigma = c.noise_sigma;
  o.exposure = c.lighting;
  o.seed = seed;
  const Eigen::Vector3d half_shift(0.5 * c.motion_blur_px * T.translation().z() / rig.left->K()(0, 0), 0, 0);
  const Transform start = MakeTransform(Eigen::Matrix3d::Identity(), -half_shift);
  const Transform end = MakeTransform(Eigen::Matrix3d::Identity(), half_shift);
  if (c.motion_blur_px > 0) o.blur_steps = 21;
  SimPair p;
  for (int side = 0; side < 2; ++side) {
    o.frame_index = side;
    const Transform T_world_cam = side ? rig.T_rl.inverse() : Transform::Identity();
    const Transform T_start = T_world_cam * start, T_end = T_world_cam * end;
    Image img = c.motion_blur_px > 0 ? sim::Render(scene, side ? rig.table_r : rig.table_l, T_start, o, &T_end)
                                     : sim::Render(scene, side ? rig.table_r : rig.table_l, T_world_cam, o);
    (side ? p.right_img : p.left_img) = std::move(img);
  }
  p.left = cv::Mat(p.left_img.height, p.left_img.width, CV_8UC3, p.left_img.data());
  p.right = cv::Mat(p.right_img.height, p.right_img.width, CV_8UC3, p.right_img.data());
  return p;
}

// Mean signed offset (px) of the detected corners from the true ones along the
// outward direction (true centre → true corner), best cyclic correspondence in
// either orientation: the common inward/outward edge-location bias.
inline double OutwardOffset(const Quad& q, const std::array<Eigen::Vector2d, 4>& truth) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& t : truth) c += t / 4;
  double best = 1e18, off = 0;
  for (int s = 0; s < 4; ++s) {
    for (int dir = 0; dir < 2; ++dir) {
      double e = 0, o = 0;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d& d = q.corners[dir ? (4 + s - i) % 4 : (i + s) % 4];
        e += (d - truth[i]).squaredNorm();
        o += (d - truth[i]).dot((truth[i] - c).normalized()) / 4;
      }
      if (e < best) best = e, off = o;
    }
  }
  return off;
}

}  // namespace vgrasp::testing
