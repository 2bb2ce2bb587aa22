// pose_estimator `ippe`: OpenCV's solvePnP with SOLVEPNP_IPPE (Collins &
// Bartoli's infinitesimal plane-based pose) on the LEFT camera, for comparison.
// The corners are undistorted through the CameraModel first, so OpenCV sees an
// ideal pinhole camera. Both planar solutions are returned (the second in
// `alternative`); "ambiguous" is flagged when their reprojection errors are
// within `ambiguity_px` of each other.
#include <opencv2/calib3d.hpp>

#include <limits>

#include "components.h"
#include "estimator_common.h"
#include "vgrasp/math/rotation.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {
namespace {

class Ippe : public PoseEstimator {
 public:
  explicit Ippe(const IppeOptions& o) : cp_(o.common), ambiguity_px_(o.ambiguity_px) {}

  PoseEstimate Estimate(const RectangleObservation& obs) const override {
    PoseEstimate est;
    if (!CheckObservation(obs, false, &est)) return est;
    const double w = obs.width_mm, h = obs.height_mm;
    std::array<Eigen::Vector2d, 4> q = obs.left_quad->corners;
    if (SignedArea(q) < 0) std::swap(q[1], q[3]);
    const Eigen::Matrix3d K = obs.left->K();
    const cv::Matx33d Kcv(K(0, 0), 0, K(0, 2), 0, K(1, 1), K(1, 2), 0, 0, 1);
    const auto model = RectangleCorners(w, h);
    std::vector<cv::Point3d> obj;
    for (const auto& X : model) obj.emplace_back(X.x(), X.y(), 0);
    double best = std::numeric_limits<double>::infinity(), alt_err = best;
    Transform T_best, T_alt;
    bool have_alt = false;
    int best_shift = 0;
    // Shifts 2, 3 are the 180° twins of 0, 1, but OpenCV's IPPE is unreliable
    // when the answer is a rotation by exactly π (fronto-parallel, upside down),
    // so all four are tried.
    for (int s = 0; s < 4; ++s) {
      std::vector<cv::Point2d> img;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d u = obs.left->UndistortPixel(q[(i + s) % 4]);
        img.emplace_back(u.x(), u.y());
      }
      std::vector<cv::Mat> rvecs, tvecs;
      cv::Mat errs;
      int n = 0;
      try {
        n = cv::solvePnPGeneric(obj, img, Kcv, cv::noArray(), rvecs, tvecs, false, cv::SOLVEPNP_IPPE,
                                cv::noArray(), cv::noArray(), errs);
      } catch (const cv::Exception& e) {
        est.message = std::string("solvePnP failed: ") + e.what();
        continue;
      }
      for (int k = 0; k < n; ++k) {
        const double err = errs.at<double>(k);
        const Eigen::Vector3d rv(rvecs[k].at<double>(0), rvecs[k].at<double>(1), rvecs[k].at<double>(2));
        const Eigen::Vector3d tv(tvecs[k].at<double>(0), tvecs[k].at<double>(1), tvecs[k].at<double>(2));
        const Transform T = MakeTransform(RotationFromAxisAngle(rv), tv);
        if (err < best) {
          best = err;
          T_best = T;
          best_shift = s;
          have_alt = false;
          if (n > 1) {
            const int o = 1 - k;
            alt_err = errs.at<double>(o);
            const Eigen::Vector3d ro(rvecs[o].at<double>(0), rvecs[o].at<double>(1), rvecs[o].at<double>(2));
            const Eigen::Vector3d to(tvecs[o].at<double>(0), tvecs[o].at<double>(1), tvecs[o].at<double>(2));
            T_alt = MakeTransform(RotationFromAxisAngle(ro), to);
            have_alt = true;
          }
        }
      }
    }
    if (!std::isfinite(best)) {
      if (est.message.empty()) est.message = "solvePnP (IPPE) found no solution";
      return est;
    }
    double margin = 0;
    const Transform Tc = CanonicalRectanglePose(T_best, w, h, obs.prior_T_cam_rect, &margin);
    std::array<Eigen::Vector2d, 4> cs;
    for (int i = 0; i < 4; ++i) cs[i] = q[(i + best_shift) % 4];
    est.left_corners = ReorderForSymmetry(cs, T_best.inverse() * Tc, w, h);
    est.T_cam_rect = Tc;
    if (have_alt) {
      est.alternative = CanonicalRectanglePose(T_alt, w, h, Tc);
      if (alt_err - best < ambiguity_px_) est.flags.push_back("ambiguous");
    }
    FinishEstimate(obs, cp_, margin, &est);
    return est;
  }

 private:
  CommonEstimatorOptions cp_;
  double ambiguity_px_;
};

}  // namespace

ParamSchema IppeSchema() { return SchemaFor<IppeOptions>(); }
std::unique_ptr<PoseEstimator> MakeIppe(const Value& p) {
  return std::make_unique<Ippe>(OptionsFromValue<IppeOptions>(p, "pose_estimator/ippe"));
}

}  // namespace vgrasp::perception
