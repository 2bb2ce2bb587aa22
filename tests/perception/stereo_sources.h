// The two image sources of the perception benchmarks and tests behind one
// interface (issue 15): "sim" — plugins/sim's renderer (sim_stereo.h: rays cast
// with Unproject, 16-sample box-filter anti-aliasing, Lambertian shading) — and
// "independent" — the exact area-coverage rasteriser of independent_renderer.h
// (outlines projected with Project; no code shared with plugins/sim). Both draw
// the chapter's rig; each says which cameras the estimators must use and gives
// the ground truth. Link vgrasp_sim and vgrasp_independent_renderer.
//
//   for (const auto& src : BothStereoSources(PerceptionRegistry())) {
//     StereoShot s = src->Render(T_left_rect, 100, 100, conditions, seed);
//     ... detect s.left / s.right with src->left() / src->right() ...
//   }
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "perception/image_conditions.h"
#include "perception/independent_renderer.h"
#include "perception/sim_stereo.h"
#include "vgrasp/camera/rig_file.h"

namespace vgrasp::testing {

struct StereoShot {
  Image left, right;                               // 8-bit BGR
  Transform T_left_rect = Transform::Identity();   // ground truth
  std::array<Eigen::Vector2d, 4> left_corners_px, right_corners_px;  // true corners, canonical order
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;
  virtual const char* name() const = 0;
  virtual const CameraModel& left() const = 0;
  virtual const CameraModel& right() const = 0;
  virtual Transform T_right_left() const = 0;
  virtual StereoShot Render(const Transform& T_left_rect, double width_mm, double height_mm,
                            const ImageConditions& conditions, unsigned seed) const = 0;
};

class SimStereoSource : public StereoSource {
 public:
  explicit SimStereoSource(Registry& reg) : rig_(reg) {}
  const char* name() const override { return "sim"; }
  const CameraModel& left() const override { return *rig_.left; }
  const CameraModel& right() const override { return *rig_.right; }
  Transform T_right_left() const override { return rig_.T_rl; }
  StereoShot Render(const Transform& T, double w, double h, const ImageConditions& c, unsigned seed) const override {
    SimPair p = RenderSimPair(rig_, T, w, h, c, seed);
    StereoShot s;
    s.left = std::move(p.left_img);
    s.right = std::move(p.right_img);
    s.T_left_rect = T;
    s.left_corners_px = TrueCorners(*rig_.left, T, w, h);
    s.right_corners_px = TrueCorners(*rig_.right, rig_.T_rl * T, w, h);
    return s;
  }
  const SimRig& rig() const { return rig_; }

 private:
  SimRig rig_;
};

// The chapter's rig as its rig file states it (resources/rigs/chapter2007.yaml);
// its cameras come from this build's camera_models plugin, loaded into
// Registry::Default() (which the rig reader uses) when not there yet.
inline StereoRig ChapterRigFromFile() {
  if (!Registry::Default().Find(CameraModel::kKind, "radial2"))
    Registry::Default().LoadFile(std::string(VGRASP_PLUGIN_DIR) + "/camera_models.so");
  return LoadStereoRig("chapter2007");
}

class IndependentStereoSourceAdapter : public StereoSource {
 public:
  IndependentStereoSourceAdapter() : src_(ChapterRigFromFile()) {}
  const char* name() const override { return "independent"; }
  const CameraModel& left() const override { return src_.rig().left(); }
  const CameraModel& right() const override { return src_.rig().right(); }
  Transform T_right_left() const override { return src_.rig().T_right_left(); }
  StereoShot Render(const Transform& T, double w, double h, const ImageConditions& c, unsigned seed) const override {
    IndependentScene scene;
    scene.T_left_rect = T;
    scene.width_mm = w, scene.height_mm = h;
    scene.conditions = c;
    scene.seed = seed;
    IndependentStereoPair p = src_.Render(scene);
    StereoShot s;
    s.left = std::move(p.left.image);
    s.right = std::move(p.right.image);
    s.T_left_rect = T;
    s.left_corners_px = p.left.corners_px;
    s.right_corners_px = p.right.corners_px;
    return s;
  }

 private:
  IndependentStereoSource src_;
};

inline std::vector<std::unique_ptr<StereoSource>> BothStereoSources(Registry& reg) {
  std::vector<std::unique_ptr<StereoSource>> v;
  v.push_back(std::make_unique<SimStereoSource>(reg));
  v.push_back(std::make_unique<IndependentStereoSourceAdapter>());
  return v;
}

}  // namespace vgrasp::testing
