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

// A quadrilateral's four vertices in a consistent order: counter-clockwise
// as seen in the image starting from the vertex nearest the top-left
// (see docs/algorithms.md for how this maps to the rectangle frame).
struct Quad {
  std::array<Eigen::Vector2d, 4> corners;        // real pixels
  std::array<Eigen::Vector2d, 4> ideal_corners;  // undistorted pixels
  double edge_rms_px = 0;                        // side-fit residual
  bool occluded_corner = false;                  // one corner inferred from sides
};

struct Features {
  std::vector<Blob> blobs;   // largest first
  std::vector<Quad> quads;   // best first
  std::string message;       // why nothing was found, when nothing was
};

}  // namespace vgrasp
