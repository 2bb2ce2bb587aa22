// What feature detectors extract from an image. Pixels are real (distorted)
// pixels unless a field says `ideal`.
#pragma once

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace vgrasp {

// A colour blob: the IBVS features f = (u, v, s, θ) of the chapter's eq. 45.
struct Blob {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // px
  double area_px = 0;
  double angle_rad = 0;   // principal axis from image moments, in (-π/2, π/2]
  Eigen::Vector4i bbox = Eigen::Vector4i::Zero();  // x, y, w, h
};

// A quadrilateral's four vertices in a consistent order: positive signed area
// in (u, v) pixel coordinates (v down, so on screen: top-left, top-right,
// bottom-right, bottom-left for an upright mark), starting from the vertex with
// the smallest u + v (nearest the top-left). That is the orientation of the
// canonical rectangle-corner order of vgrasp/perception/rectangle_pose.h; the
// pose estimators decide which side is the width and resolve the symmetry (see
// docs/algorithms.md, "Perception").
struct Quad {
  std::array<Eigen::Vector2d, 4> corners;        // real pixels
  std::array<Eigen::Vector2d, 4> ideal_corners;  // undistorted pixels
  double edge_rms_px = 0;                        // side-fit residual
  bool occluded_corner = false;                  // one corner inferred from sides
  int occluded_index = -1;                       // which one (0..3), or -1
  double area_px = 0;                            // quad area (real pixels)
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  // of the colour blob (px)
  // The sub-pixel edge samples (ideal = undistorted pixels) each side was fitted
  // to, side i running from corners[i] to corners[(i + 1) % 4]; empty when the
  // corners did not come from an edge fit (e.g. given on the command line).
  // shape_constraint_stereo refines on them (point-to-line distances).
  std::array<std::vector<Eigen::Vector2d>, 4> side_points;
};

// A calibration target's inner corners (real pixels) in the target's own
// row-major order: corner (r, c) of a rows × cols grid at index r * cols + c.
struct CornerGrid {
  int rows = 0, cols = 0;
  std::vector<Eigen::Vector2d> corners;  // empty: the target was not found
};

struct Features {
  std::vector<Blob> blobs;   // largest first
  std::vector<Quad> quads;   // best first
  std::string message;       // why nothing was found, when nothing was
  CornerGrid grid;           // calibration-target detectors (chessboard)
};

}  // namespace vgrasp
