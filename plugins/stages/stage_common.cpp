#include "stage_common.h"

#include <algorithm>

#include <Eigen/Dense>
#include <cmath>

#include "vgrasp/camera/triangulation.h"
#include "vgrasp/math/rotation.h"

namespace vgrasp::stages {

std::optional<ImageRect> TrackingWindow(const ImageRect& box, const Eigen::Vector2d& motion_px, int width, int height) {
  if (box.empty() || width <= 0 || height <= 0) return std::nullopt;
  const double side = std::max(box.width, box.height);
  const double margin = std::max<double>(kWindowMinMarginPx, kWindowMarginFraction * side) +
                        kWindowMotionGain * (std::abs(motion_px.x()) + std::abs(motion_px.y()));
  const ImageRect all{0, 0, width, height};
  const ImageRect w = box.Grow(static_cast<int>(std::ceil(margin))).Intersect(all);
  if (w.empty() || static_cast<double>(w.area()) > kWindowMaxFraction * static_cast<double>(all.area()))
    return std::nullopt;
  return w;
}

namespace {

ImageRect BlobBox(const Blob& b) { return ImageRect{b.bbox[0], b.bbox[1], b.bbox[2], b.bbox[3]}; }

// Does the box touch an edge of `valid` that is not the image's own border?
bool TouchesInnerEdge(const ImageRect& box, const ImageRect& valid, int width, int height) {
  return (valid.x > 0 && box.x <= valid.x) || (valid.y > 0 && box.y <= valid.y) ||
         (valid.x2() < width && box.x2() >= valid.x2()) || (valid.y2() < height && box.y2() >= valid.y2());
}

}  // namespace

void Look(StageContext& ctx, const Observation& obs, const std::string& camera, FeatureDetector& detector,
          double min_area_px, Sighting* last) {
  last->updated = false;
  auto request = [&] {
    ctx.RequestCamera(camera, ctx.camera_windows() ? last->next_window : std::nullopt,
                      last->blob.has_value() || last->quad.has_value());
  };
  auto it = obs.cameras.find(camera);
  if (it == obs.cameras.end() || !it->second.fresh || it->second.image.empty() ||
      it->second.stamp_s == last->stamp_s) {
    request();
    return;
  }
  const Image& image = it->second.image;
  const Features f = detector.Detect(image, ctx.model().camera(camera));
  last->clipped = false;
  if (image.windowed()) {
    const ImageRect valid = image.ValidRect();
    for (const auto& b : f.blobs)
      if (b.area_px >= min_area_px && TouchesInnerEdge(BlobBox(b), valid, image.width, image.height))
        last->clipped = true;
    if (last->clipped) {
      // Cut by the window: not a measurement. The next frame is whole.
      last->stamp_s = it->second.stamp_s;
      last->next_window.reset();
      last->track_stamp_s = -1;
      CameraFeatures cut;
      cut.message = "detection cut by the tracking window; next frame whole";
      ctx.features()[camera] = cut;
      request();
      return;
    }
  }
  last->stamp_s = it->second.stamp_s;
  last->updated = true;
  last->blob.reset();
  last->blobs.clear();
  last->quad.reset();
  ImageRect box;
  for (const auto& b : f.blobs)
    if (b.area_px >= min_area_px) {
      if (!last->blob) last->blob = b;
      last->blobs.push_back(b);
      box = box.Union(BlobBox(b));
    }
  if (!f.quads.empty()) {
    last->quad = f.quads.front();
    double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
    for (const auto& c : last->quad->corners) {
      x0 = std::min(x0, c.x()), y0 = std::min(y0, c.y());
      x1 = std::max(x1, c.x()), y1 = std::max(y1, c.y());
    }
    const int ix = static_cast<int>(std::floor(x0)), iy = static_cast<int>(std::floor(y0));
    box = box.Union(ImageRect{ix, iy, static_cast<int>(std::ceil(x1)) - ix + 1, static_cast<int>(std::ceil(y1)) - iy + 1});
  }
  // The window for the next frame: around what was found, grown by the box's
  // motion over the last frame interval (centre shift + growth).
  if (box.empty()) {
    last->next_window.reset();
    last->track_stamp_s = -1;
  } else {
    Eigen::Vector2d motion = Eigen::Vector2d::Zero();
    if (last->track_stamp_s >= 0 && !last->track_box.empty()) {
      const ImageRect& p = last->track_box;
      motion.x() = std::abs(0.5 * (box.x + box.x2()) - 0.5 * (p.x + p.x2())) +
                   std::max(0.0, 0.5 * (box.width - p.width));
      motion.y() = std::abs(0.5 * (box.y + box.y2()) - 0.5 * (p.y + p.y2())) +
                   std::max(0.0, 0.5 * (box.height - p.height));
    }
    last->track_box = box;
    last->track_stamp_s = it->second.stamp_s;
    last->track_motion_px = motion;
    last->next_window = TrackingWindow(box, motion, image.width, image.height);
  }
  request();
  CameraFeatures seen;
  seen.blob = last->blob;
  if (last->quad) seen.quad = last->quad->corners;
  seen.message = f.message;
  if (image.windowed()) seen.window = image.ValidRect();
  ctx.features()[camera] = seen;
}

std::optional<Eigen::Vector3d> Triangulate(const CameraModel& left, const CameraModel& right,
                                           const Transform& T_right_left, const Eigen::Vector2d& px_left,
                                           const Eigen::Vector2d& px_right) {
  const RayMidpoint m = TriangulateRayMidpoint(left.Unproject(px_left), right.Unproject(px_right), T_right_left);
  if (!m.ok || m.range_left <= 0 || m.range_right <= 0) return std::nullopt;
  return m.p_left;
}

std::optional<StereoMark> MatchStereoBlobs(const StageContext& ctx, const Sighting& left, const Sighting& right,
                                           double mark_area_mm2, double max_gap_mm, double min_ratio, double max_ratio,
                                           const std::optional<Eigen::Vector3d>& near_left, double near_mm) {
  const CameraModel* L = ctx.model().camera("head_left");
  const CameraModel* R = ctx.model().camera("head_right");
  if (!L || !R) return std::nullopt;
  const Transform T_left_right = ctx.model().T_right_left.inverse();
  const Eigen::Vector4d kl = L->intrinsics();
  std::optional<StereoMark> best;
  const size_t n = std::min<size_t>(left.blobs.size(), 6), m = std::min<size_t>(right.blobs.size(), 6);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < m; ++j) {
      const auto p = Triangulate(*L, *R, ctx.model().T_right_left, left.blobs[i].centroid, right.blobs[j].centroid);
      if (!p) continue;
      // Gap between the two rays at the solution.
      const Eigen::Vector3d d1 = L->Unproject(left.blobs[i].centroid).normalized();
      const Eigen::Vector3d d2 = (T_left_right.linear() * R->Unproject(right.blobs[j].centroid)).normalized();
      const Eigen::Vector3d o2 = T_left_right.translation();
      const double gap = (*p - p->dot(d1) * d1).norm() + ((*p - o2) - (*p - o2).dot(d2) * d2).norm();
      if (gap > max_gap_mm) continue;
      const double z = p->z();
      const double area_mm2 = left.blobs[i].area_px * z * z / (kl[0] * kl[1]);
      if (mark_area_mm2 > 0 && (area_mm2 < min_ratio * mark_area_mm2 || area_mm2 > max_ratio * mark_area_mm2)) continue;
      if (near_left && (*p - *near_left).norm() > near_mm) continue;
      if (!best || gap < best->gap_mm) best = StereoMark{*p, gap, area_mm2};
    }
  return best;
}

Eigen::Vector2d NeckTrack(const RobotModel& model, const Eigen::Vector2d& neck_q, const Eigen::Vector3d& p_base,
                          double gain, double max_rate) {
  auto image_point = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d {
    const Transform T_base_cam = model.neck.Forward(q) * model.T_head_cam;
    const Eigen::Vector3d p = T_base_cam.inverse() * p_base;
    if (p.z() < 1) return Eigen::Vector2d(1e3, 1e3);
    return p.head<2>() / p.z();
  };
  const Eigen::Vector2d x = image_point(neck_q);
  if (x.cwiseAbs().maxCoeff() > 1e2) return Eigen::Vector2d::Zero();  // behind the camera
  Eigen::Matrix2d J;
  const double h = 1e-5;
  for (int j = 0; j < 2; ++j) {
    Eigen::Vector2d dq = Eigen::Vector2d::Zero();
    dq[j] = h;
    J.col(j) = (image_point(neck_q + dq) - image_point(neck_q - dq)) / (2 * h);
  }
  const double lambda = 1e-3;
  const Eigen::Vector2d q_dot = -gain * (J.transpose() * J + lambda * Eigen::Matrix2d::Identity()).ldlt().solve(J.transpose() * x);
  return SaturateNorm(q_dot, max_rate);
}

Transform MeanTransform(const std::vector<Transform>& Ts) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Quaterniond q0(Ts.front().linear());
  for (const auto& T : Ts) {
    p += T.translation();
    Eigen::Quaterniond qi(T.linear());
    if (qi.dot(q0) < 0) qi.coeffs() *= -1;  // one hemisphere
    q += qi.coeffs();
  }
  Eigen::Quaterniond qm;
  qm.coeffs() = q.normalized();
  return MakeTransform(qm.toRotationMatrix(), p / static_cast<double>(Ts.size()));
}

Twist HandTwistFromCameraTwist(const Transform& T_base_hand, const Transform& T_hand_cam, const Twist& cam_twist) {
  const Transform T_base_cam = T_base_hand * T_hand_cam;
  const Eigen::Vector3d w = T_base_cam.linear() * cam_twist.tail<3>();
  const Eigen::Vector3d v_cam = T_base_cam.linear() * cam_twist.head<3>();
  // Rigid body: v_hand = v_cam + ω × (p_hand − p_cam).
  const Eigen::Vector3d v_hand = v_cam + w.cross(T_base_hand.translation() - T_base_cam.translation());
  Twist out;
  out << v_hand, w;
  return out;
}

Twist PoseServo(const Transform& T_base_hand, const Transform& T_base_goal, double k_pos, double k_rot,
                double max_speed_mm_s, double max_rot_rad_s) {
  const Eigen::Vector3d v = SaturateNorm(Eigen::Vector3d(k_pos * (T_base_goal.translation() - T_base_hand.translation())),
                                         max_speed_mm_s);
  // Rotation error E_R = R_hand_goal, as axis-angle in the hand frame → base.
  const Eigen::Matrix3d R_hand_goal = T_base_hand.linear().transpose() * T_base_goal.linear();
  const Eigen::Vector3d w = SaturateNorm(
      Eigen::Vector3d(k_rot * (T_base_hand.linear() * AxisAngleFromRotation(R_hand_goal))), max_rot_rad_s);
  Twist t;
  t << v, w;
  return t;
}

double WrapAngle(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a <= 0) a += 2 * M_PI;
  return a - M_PI;
}

double WrapHalfTurn(double a) {
  a = std::fmod(a + M_PI / 2, M_PI);
  if (a <= 0) a += M_PI;
  return a - M_PI / 2;
}

const char* ArmName(int arm) { return arm == 0 ? "left" : "right"; }

}  // namespace vgrasp::stages
