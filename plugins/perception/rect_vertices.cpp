// feature_detector `rect_vertices`: the vertices of a coloured rectangle mark,
// the chapter's path (§4, "Features") made sub-pixel and robust:
//  1. colour segmentation (coarse subsampled pass → candidate regions → full
//     resolution HSV mask, opening, connected components);
//  2. the blob's boundary points are distortion-corrected (ideal pixels) — we
//     correct the points, not the whole image, which is equivalent for lines and
//     ~100x cheaper;
//  3. a Hough transform over those points gives up to six candidate lines
//     (sequential peak picking, removing each line's votes);
//  4. the four lines whose quadrilateral best explains the boundary and contains
//     the blob are the sides (an occluder cutting one corner adds a line that
//     fails the containment test);
//  5. sub-pixel: along each side, the edge is located on the colour-score
//     profile across it (strongest gradient, parabolic peak) in the REAL image,
//     mapped to the ideal domain, and the side is re-fitted there by robust total
//     least squares (so occluded stretches and corners drop out);
//  6. corners = intersections of consecutive sides, mapped back to real pixels.
// Rejected: blobs not explained by four lines, too thin, touching the image
// border, or with more than one corner hidden. Order: see features.h.
#include <opencv2/imgproc.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

#include "color_segmentation.h"
#include "components.h"
#include "vgrasp/perception/rectangle_pose.h"

namespace vgrasp::perception {
namespace {

struct Line {
  Eigen::Vector2d n = Eigen::Vector2d::UnitX();  // unit normal
  double d = 0;                                  // n·x = d
  double Dist(const Eigen::Vector2d& x) const { return n.dot(x) - d; }
};

bool Intersect(const Line& a, const Line& b, Eigen::Vector2d* x) {
  Eigen::Matrix2d A;
  A << a.n.transpose(), b.n.transpose();
  const double det = A.determinant();
  if (std::abs(det) < 1e-9) return false;
  *x = A.inverse() * Eigen::Vector2d(a.d, b.d);
  return true;
}

// Total least squares line through points (≥ 2).
Line FitLine(const std::vector<Eigen::Vector2d>& pts) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : pts) c += p;
  c /= static_cast<double>(pts.size());
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  for (const auto& p : pts) C += (p - c) * (p - c).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(C);
  Line l;
  l.n = eig.eigenvectors().col(0);  // smallest eigenvalue: the normal
  l.d = l.n.dot(c);
  return l;
}

class Hough {
 public:
  Hough(const std::vector<Eigen::Vector2d>& pts, const Eigen::Vector2d& centre)
      : pts_(pts), c_(centre), used_(pts.size(), false) {
    double r = 0;
    for (const auto& p : pts) r = std::max(r, (p - c_).norm());
    R_ = static_cast<int>(std::ceil(r)) + 2;
    nrho_ = 2 * R_ + 1;
    acc_.assign(static_cast<size_t>(kTheta) * nrho_, 0);
    for (int t = 0; t < kTheta; ++t) {
      cos_[t] = std::cos(t * M_PI / kTheta);
      sin_[t] = std::sin(t * M_PI / kTheta);
      cosf_[t] = static_cast<float>(cos_[t]);
      sinf_[t] = static_cast<float>(sin_[t]);
    }
    // Vote with at most ~160 evenly spread points: the peaks only seed the
    // sides (refined on all points below), and voting is the Hough's main cost.
    stride_ = std::max<size_t>(1, pts_.size() / 160);
    for (size_t i = 0; i < pts_.size(); i += stride_) Vote(i, +1);
  }

  // Next strongest line (votes ≥ min_votes), its support removed afterwards.
  bool Next(int min_votes, Line* line, int* support) {
    // Max by a vectorisable reduction, then its first index (max_element's
    // branchy loop was the detector's hottest spot).
    int16_t top16 = 0;
    for (const int16_t v : acc_) top16 = std::max(top16, v);
    const int top = top16;
    if (top < std::max(3, min_votes / static_cast<int>(stride_))) return false;
    const int idx = static_cast<int>(std::find(acc_.begin(), acc_.end(), top16) - acc_.begin());
    const int t = idx / nrho_, rb = idx % nrho_;
    Line l;
    l.n = {cos_[t], sin_[t]};
    l.d = (rb - R_) + l.n.dot(c_);
    // Refine on the inliers, then take those within 1.5 px as the support.
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<Eigen::Vector2d> in;
      for (size_t i = 0; i < pts_.size(); ++i)
        if (!used_[i] && std::abs(l.Dist(pts_[i])) < (pass == 0 ? 2.0 : 1.5)) in.push_back(pts_[i]);
      if (in.size() < 2) break;
      l = FitLine(in);
    }
    int count = 0;
    for (size_t i = 0; i < pts_.size(); ++i) {
      if (!used_[i] && std::abs(l.Dist(pts_[i])) < 1.5) {
        used_[i] = true;
        if (i % stride_ == 0) Vote(i, -1);
        ++count;
      }
    }
    if (count == 0) {  // avoid an endless peak: clear the bin
      acc_[idx] = 0;
    }
    *line = l;
    *support = count;
    return true;
  }

 private:
  static constexpr int kTheta = 90;  // 2° bins: seeds only (refined by the TLS fits)
  void Vote(size_t i, int w) {
    const float qx = static_cast<float>(pts_[i].x() - c_.x()), qy = static_cast<float>(pts_[i].y() - c_.y());
    const float off = static_cast<float>(R_) + 0.5f;  // ρ + R + 0.5 > 0: truncation rounds
    int16_t* row = acc_.data();
    const int16_t w16 = static_cast<int16_t>(w);
    for (int t = 0; t < kTheta; ++t, row += nrho_) row[static_cast<int>(qx * cosf_[t] + qy * sinf_[t] + off)] += w16;
  }
  const std::vector<Eigen::Vector2d>& pts_;
  Eigen::Vector2d c_;
  std::vector<bool> used_;
  int R_ = 0, nrho_ = 0;
  std::vector<int16_t> acc_;  // ≤ ~320 votes a bin: 16 bits halve the peak scans' memory traffic
  size_t stride_ = 1;
  double cos_[kTheta], sin_[kTheta];
  float cosf_[kTheta], sinf_[kTheta];
};

inline float Bilinear(const cv::Mat& img, double x, double y, bool* ok) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= img.cols || y0 + 1 >= img.rows) {
    *ok = false;
    return 0;
  }
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = img.ptr<float>(y0);
  const float* r1 = img.ptr<float>(y0 + 1);
  return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x0 + 1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x0 + 1]);
}

class RectVertices : public FeatureDetector {
 public:
  explicit RectVertices(const RectVerticesOptions& o) : p_(o), color_(ColorSpec::From(o.color)) {
    PrepareColor(color_);
  }

  Features Detect(const Image& image, const CameraModel* camera) const override {
    Features f;
    if (image.empty() || image.channels != 3) {
      f.message = "rect_vertices needs a 3-channel (BGR) image";
      return f;
    }
    const cv::Mat bgr(image.height, image.width, CV_8UC3, const_cast<uint8_t*>(image.data()));
    std::vector<std::string> reasons;
    int candidates = 0;
    const ImageRect vr = image.ValidRect();  // tracking window: scan only the valid region
    for (const cv::Rect& roi : CoarseRegions(bgr, color_, p_.coarse_step, p_.min_area_px, 2 * p_.coarse_step + 6,
                                             cv::Rect(vr.x, vr.y, vr.width, vr.height))) {
      for (const ColorBlob& c : FineComponents(bgr, roi, color_, p_.morph_px, p_.min_area_px)) {
        ++candidates;
        Blob b;
        b.centroid = {c.centroid.x, c.centroid.y};
        b.area_px = c.area_px;
        b.angle_rad = c.angle_rad;
        b.bbox = {c.bbox.x, c.bbox.y, c.bbox.width, c.bbox.height};
        f.blobs.push_back(b);
        std::string why;
        Quad q;
        if (FitQuad(bgr, c, camera, &q, &why)) {
          bool dup = false;
          for (const Quad& o : f.quads) dup = dup || (o.centroid - q.centroid).norm() < 3;
          if (!dup) f.quads.push_back(q);
        } else {
          std::ostringstream os;
          os << "blob at (" << int(c.centroid.x) << ", " << int(c.centroid.y) << "), "
             << int(c.area_px) << " px: " << why;
          reasons.push_back(os.str());
        }
      }
    }
    std::sort(f.blobs.begin(), f.blobs.end(), [](const Blob& a, const Blob& b) { return a.area_px > b.area_px; });
    std::sort(f.quads.begin(), f.quads.end(), [](const Quad& a, const Quad& b) { return a.area_px > b.area_px; });
    if (static_cast<int>(f.quads.size()) > p_.max_quads) f.quads.resize(p_.max_quads);
    if (f.quads.empty()) {
      if (candidates == 0) {
        f.message = "no " + color_.name + " region of at least " + std::to_string(int(p_.min_area_px)) + " px";
      } else {
        f.message = "no " + color_.name + " quadrilateral: ";
        for (size_t i = 0; i < reasons.size(); ++i) f.message += (i ? "; " : "") + reasons[i];
      }
    }
    return f;
  }

 private:
  Eigen::Vector2d ToIdeal(const CameraModel* cam, const Eigen::Vector2d& p) const {
    return cam ? cam->UndistortPixel(p) : p;
  }
  Eigen::Vector2d ToReal(const CameraModel* cam, const Eigen::Vector2d& p) const {
    return cam ? cam->DistortPixel(p) : p;
  }

  bool FitQuad(const cv::Mat& bgr, const ColorBlob& c, const CameraModel* cam, Quad* quad,
               std::string* why) const {
    if (c.bbox.x <= 0 || c.bbox.y <= 0 || c.bbox.x + c.bbox.width >= bgr.cols ||
        c.bbox.y + c.bbox.height >= bgr.rows) {
      *why = "touches the image border (mark partly out of view)";
      return false;
    }
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(c.mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
    if (contours.empty()) {
      *why = "no boundary";
      return false;
    }
    const auto& contour = *std::max_element(contours.begin(), contours.end(),
                                            [](const auto& a, const auto& b) { return a.size() < b.size(); });
    // The boundary seeds the sides only (the sub-pixel fit below samples the
    // image itself), so at most ~320 evenly spread boundary points are
    // distortion-corrected and voted with: the lens model inversion per point
    // and the Hough/subset passes over all points were a third of the detector.
    std::vector<Eigen::Vector2d> real, ideal;
    real.reserve(contour.size());
    const size_t stride = std::max<size_t>(1, contour.size() / 320);
    ideal.reserve(contour.size() / stride + 1);
    for (size_t k = 0; k < contour.size(); ++k) {
      const Eigen::Vector2d r(contour[k].x + c.bbox.x, contour[k].y + c.bbox.y);
      real.push_back(r);
      if (k % stride == 0) ideal.push_back(ToIdeal(cam, r));
    }
    const Eigen::Vector2d centre = ToIdeal(cam, {c.centroid.x, c.centroid.y});

    // 3. Hough candidates.
    Hough hough(ideal, centre);
    std::vector<Line> lines;
    const int min_votes = std::max(6, static_cast<int>(0.04 * ideal.size()));
    // (support is counted over all points; votes over the decimated ones)
    for (int k = 0; k < 6; ++k) {
      Line l;
      int support = 0;
      if (!hough.Next(min_votes, &l, &support)) break;
      if (support < min_votes) continue;
      if (l.Dist(centre) > 0) l.n = -l.n, l.d = -l.d;  // normal points outward
      lines.push_back(l);
    }
    if (lines.size() < 4) {
      *why = "not a quadrilateral (" + std::to_string(lines.size()) + " straight sides)";
      return false;
    }
    // 4. Best 4-subset.
    const int N = static_cast<int>(ideal.size());
    double best_score = -1;
    std::array<Line, 4> sides;
    std::array<Eigen::Vector2d, 4> corners;
    const int L = static_cast<int>(lines.size());
    for (int a = 0; a < L; ++a)
      for (int b = a + 1; b < L; ++b)
        for (int cc = b + 1; cc < L; ++cc)
          for (int d = cc + 1; d < L; ++d) {
            std::array<Line, 4> s = {lines[a], lines[b], lines[cc], lines[d]};
            std::sort(s.begin(), s.end(), [](const Line& x, const Line& y) {
              return std::atan2(x.n.y(), x.n.x()) < std::atan2(y.n.y(), y.n.x());
            });
            std::array<Eigen::Vector2d, 4> q;
            bool ok = true;
            for (int i = 0; i < 4 && ok; ++i) {
              const Line& l0 = s[i];
              const Line& l1 = s[(i + 1) % 4];
              double ang = std::atan2(l1.n.y(), l1.n.x()) - std::atan2(l0.n.y(), l0.n.x());
              if (ang < 0) ang += 2 * M_PI;
              ok = ang > 15 * M_PI / 180 && ang < 165 * M_PI / 180 && Intersect(l0, l1, &q[i]);
            }
            if (!ok) continue;
            int inliers = 0, outside = 0;
            for (const auto& p : ideal) {
              double worst = -1e9, nearest = 1e9;
              for (const Line& l : s) {
                const double dd = l.Dist(p);
                worst = std::max(worst, dd);
                nearest = std::min(nearest, std::abs(dd));
              }
              if (worst > 2.0) ++outside;
              else if (nearest < 1.5) ++inliers;
            }
            if (outside > 0.03 * N) continue;
            if (inliers > best_score) {
              best_score = inliers;
              sides = s;
              // Corner i is between side i−1 and side i: re-index so that side i
              // runs from corner i to corner i+1.
              for (int i = 0; i < 4; ++i) corners[(i + 1) % 4] = q[i];
            }
          }
    if (best_score < 0) {
      *why = "not a quadrilateral (no four sides enclose the blob)";
      return false;
    }
    if (best_score < p_.min_boundary_fraction * N) {
      std::ostringstream os;
      os << "not a quadrilateral (only " << int(100 * best_score / N) << "% of its boundary on four lines)";
      *why = os.str();
      return false;
    }

    // 5. Sub-pixel side fits. Score image over the blob's neighbourhood.
    const cv::Rect area = cv::Rect(c.bbox.x - 8, c.bbox.y - 8, c.bbox.width + 16, c.bbox.height + 16) &
                          cv::Rect(0, 0, bgr.cols, bgr.rows);
    cv::Mat score = ScratchMat(kScratchScore, area.height, area.width, CV_32F);
    ColorScore(bgr(area), color_, &score);
    const Eigen::Vector2d off(area.x, area.y);
    const float* const score_data = score.ptr<float>();
    const size_t score_step = score.step1();
    const int score_cols = score.cols, score_rows = score.rows;
    std::array<Line, 4> fitted;
    std::array<std::vector<Eigen::Vector2d>, 4> fitted_points;
    double ss = 0;
    int nres = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d a = corners[i], b = corners[(i + 1) % 4];
      const Line& side = sides[i];
      const double len = (b - a).norm();
      if (len < p_.min_side_px) {
        *why = "a side is shorter than min_side_px";
        return false;
      }
      const int ns = std::clamp(static_cast<int>(len / 1.5), 8, 80);
      std::vector<Eigen::Vector2d> pts;
      std::vector<double> strength;
      // The side's image in the REAL image is the distorted line: map 9 anchors
      // (and their normals) through the lens and interpolate between them
      // (distortion is smooth: the interpolation error is far below 0.001 px,
      // and it saves ~2 model inversions per sample).
      constexpr int kAnchors = 9;
      std::array<Eigen::Vector2d, kAnchors> aq, an;
      for (int j = 0; j < kAnchors; ++j) {
        const double t = 0.1 + 0.8 * j / (kAnchors - 1.0);
        const Eigen::Vector2d q = a + t * (b - a);
        aq[j] = ToReal(cam, q);
        an[j] = (ToReal(cam, q + side.n) - aq[j]).normalized();
      }
      struct Sample {
        Eigen::Vector2d qr, nr;
        double s = 0, A = 0, B = 0;
      };
      std::vector<Sample> samples;
      samples.reserve(ns);
      for (int k = 0; k < ns; ++k) {
        const double f = (k + 0.5) / ns * (kAnchors - 1);
        const int j = std::min(static_cast<int>(f), kAnchors - 2);
        const double w1 = f - j;
        const Eigen::Vector2d qr = (1 - w1) * aq[j] + w1 * aq[j + 1];
        const Eigen::Vector2d nr = ((1 - w1) * an[j] + w1 * an[j + 1]).normalized();
        // Profile across the side, s = −3 … +3 px in 0.25 px steps. The edge is
        // where the "area" under the normalised profile puts it: for a
        // pixel-integrated (anti-aliased) step this is unbiased whatever the
        // edge's phase against the pixel grid (a gradient-peak locator is biased
        // towards half-pixel positions on axis-aligned edges). The normalised
        // samples are NOT clipped to [0, 1]: the window is centred on the Hough
        // side, not on the edge, and clipping the plateau noise then shifts the
        // sum — measured on simulator renders: a common inward corner offset of
        // 0.005 px at σ = 2 and 0.02–0.04 px at σ = 8 grey levels, which the
        // size-constrained fit turned into depth. Only gross outliers (texture,
        // clutter) are limited. (Re-centring each profile's window on its own
        // first estimate is no cure: a window placed by the noisy estimate is
        // itself biased; the second stage below centres on the fitted SIDE.)
        constexpr int kS = 25;
        constexpr double kStep = 0.25;
        float prof[kS];
        bool ok = true;
        {
          // The sample positions (accumulated exactly as before), a bounds check
          // for the whole profile at once (Bilinear's per-sample test: 0 ≤ x <
          // cols − 1; written so that NaN fails), then the interpolation
          // without per-sample tests (x, y ≥ 0, so truncation is floor) — the
          // same float arithmetic as Bilinear, hence the same values.
          const Eigen::Vector2d x0 = qr - 3.0 * nr - off, dx = kStep * nr;
          double xs[kS], ys[kS];
          double x = x0.x(), y = x0.y();
          for (int jj = 0; jj < kS; ++jj, x += dx.x(), y += dx.y()) xs[jj] = x, ys[jj] = y;
          const double xmax = score_cols - 1, ymax = score_rows - 1;
          for (int jj = 0; jj < kS && ok; ++jj)
            ok = xs[jj] >= 0 && xs[jj] < xmax && ys[jj] >= 0 && ys[jj] < ymax;
          for (int jj = 0; jj < kS && ok; ++jj) {
            const int ix = static_cast<int>(xs[jj]), iy = static_cast<int>(ys[jj]);
            const float fx = static_cast<float>(xs[jj] - ix), fy = static_cast<float>(ys[jj] - iy);
            const float* r0 = score_data + static_cast<size_t>(iy) * score_step;
            const float* r1 = r0 + score_step;
            prof[jj] = (1 - fy) * ((1 - fx) * r0[ix] + fx * r0[ix + 1]) + fy * ((1 - fx) * r1[ix] + fx * r1[ix + 1]);
          }
        }
        if (!ok) continue;
        const double A = (prof[0] + prof[1] + prof[2]) / 3.0;               // inside
        const double B = (prof[kS - 1] + prof[kS - 2] + prof[kS - 3]) / 3.0;  // outside
        const double contrast = A - B;
        if (contrast < 10) continue;
        const float inv = static_cast<float>(1.0 / contrast), Bf = static_cast<float>(B);
        float sum = 0;
        for (int jj = 0; jj < kS; ++jj) sum += std::clamp((prof[jj] - Bf) * inv, -1.0f, 2.0f);
        const double s_edge = -3.0 + kStep * (sum - 0.5);
        // (mapped exactly: interpolating the ideal point between the anchors
        // misses the distorted side's sagitta, a 0.004 px outward bias)
        pts.push_back(ToIdeal(cam, qr + s_edge * nr));
        strength.push_back(contrast);
        samples.push_back({qr, nr, s_edge, A, B});
      }
      if (pts.size() < 5) {
        *why = "too few edge points along a side";
        return false;
      }
      std::vector<double> sorted = strength;
      std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
      const double med = sorted[sorted.size() / 2];
      std::vector<int> keep;
      for (size_t k = 0; k < pts.size(); ++k)
        if (strength[k] >= 0.4 * med && std::abs(side.Dist(pts[k])) < 2.5) keep.push_back(static_cast<int>(k));
      // Robust total-least-squares fit of pts[keep] (drops occluded stretches,
      // clutter and the corners' rounding).
      auto robust_fit = [&](const std::vector<Eigen::Vector2d>& P, std::vector<int>* K, Line* out) {
        if (K->size() < 5) return false;
        auto fit = [&](const std::vector<int>& idx) {
          std::vector<Eigen::Vector2d> q;
          q.reserve(idx.size());
          for (int k : idx) q.push_back(P[k]);
          return FitLine(q);
        };
        Line l = fit(*K);
        for (int it = 0; it < 3; ++it) {
          std::vector<double> r;
          for (int k : *K) r.push_back(std::abs(l.Dist(P[k])));
          std::vector<double> rs = r;
          std::nth_element(rs.begin(), rs.begin() + rs.size() / 2, rs.end());
          const double thr = std::max(0.35, 3 * 1.4826 * rs[rs.size() / 2]);
          std::vector<int> next;
          for (size_t m = 0; m < K->size(); ++m)
            if (r[m] <= thr) next.push_back((*K)[m]);
          if (next.size() < 5 || next.size() == K->size()) break;
          K->swap(next);
          l = fit(*K);
        }
        *out = l;
        return true;
      };
      Line l;
      if (!robust_fit(pts, &keep, &l)) {
        *why = "too few edge points along a side";
        return false;
      }
      // Second stage: each profile again, in a narrow window (±edge_window_px)
      // centred on the FITTED side (whose position hardly depends on any one
      // profile's noise, so the window placement does not bias), normalised by
      // the side's median inside level and a local median outside level. The
      // wide first window sums the noise of ~6 px of plateau per profile; this
      // one ~3 px. OFF by default: on the benchmark's simulator renders it
      // lowers the corner noise by ~25 % (and the stereo pose errors by 10–20 %)
      // but shows a small inward bias (−0.009 px at σ = 8, −0.001 px at σ = 2,
      // none without noise) whose source is not found yet; the one-pass
      // estimate is unbiased to ±0.002 px.
      if (p_.edge_window_px > 0) {
        const double h = p_.edge_window_px;
        const int n2 = static_cast<int>(std::lround(2 * h / 0.25)) + 1;
        const double h2 = 0.25 * (n2 - 1) / 2;
        std::vector<double> As;
        for (int k : keep) As.push_back(samples[k].A);
        std::nth_element(As.begin(), As.begin() + As.size() / 2, As.end());
        const double A_side = As[As.size() / 2];
        std::vector<Eigen::Vector2d> pts2(pts.size());
        std::vector<int> keep2;
        for (size_t m = 0; m < keep.size(); ++m) {
          const Sample& sm = samples[keep[m]];
          double Bn[7];
          int nb = 0;
          for (int o = -3; o <= 3; ++o) {
            const int mm = static_cast<int>(m) + o;
            if (mm >= 0 && mm < static_cast<int>(keep.size())) Bn[nb++] = samples[keep[mm]].B;
          }
          std::nth_element(Bn, Bn + nb / 2, Bn + nb);
          const double B = Bn[nb / 2], contrast = A_side - B;
          if (contrast < 10) continue;
          // The side's position along this profile (ideal and real offsets
          // agree to the lens's local scale, ~1 % — of a residual of ~0.1 px).
          const double c = sm.s - l.Dist(pts[keep[m]]);
          bool ok = true;
          double sum = 0;
          for (int jj = 0; jj < n2 && ok; ++jj) {
            const Eigen::Vector2d x = sm.qr + (c - h2 + 0.25 * jj) * sm.nr - off;
            const double v = Bilinear(score, x.x(), x.y(), &ok);
            sum += std::clamp((v - B) / contrast, -1.0, 2.0);
          }
          if (!ok) continue;
          const double s2 = c - h2 - 0.125 + 0.25 * sum;
          pts2[keep[m]] = ToIdeal(cam, sm.qr + s2 * sm.nr);
          keep2.push_back(keep[m]);
        }
        Line l2;
        if (robust_fit(pts2, &keep2, &l2)) {
          l = l2;
          pts.swap(pts2);
          keep.swap(keep2);
        }
      }
      if (l.n.dot(side.n) < 0) l.n = -l.n, l.d = -l.d;
      for (int k : keep) ss += l.Dist(pts[k]) * l.Dist(pts[k]);
      nres += static_cast<int>(keep.size());
      fitted[i] = l;
      fitted_points[i].clear();
      for (int k : keep) fitted_points[i].push_back(pts[k]);
    }
    quad->edge_rms_px = std::sqrt(ss / std::max(1, nres));
    if (quad->edge_rms_px > p_.max_edge_rms_px) {
      std::ostringstream os;
      os << "sides are not straight (edge fit RMS " << quad->edge_rms_px << " px)";
      *why = os.str();
      return false;
    }
    // 6. Corners.
    std::array<Eigen::Vector2d, 4> ic, rc;
    for (int i = 0; i < 4; ++i) {
      if (!Intersect(fitted[(i + 3) % 4], fitted[i], &ic[i])) {
        *why = "parallel adjacent sides";
        return false;
      }
      rc[i] = ToReal(cam, ic[i]);
    }
    if (SignedArea(rc) < 0) {
      std::swap(ic[1], ic[3]);
      std::swap(rc[1], rc[3]);
    }
    // Hidden corners: a visible corner lies on the blob boundary.
    int hidden = 0, hidden_index = -1;
    for (int i = 0; i < 4; ++i) {
      double dmin = 1e9;
      for (const auto& p : real) dmin = std::min(dmin, (p - rc[i]).squaredNorm());
      if (std::sqrt(dmin) > p_.occlusion_px) ++hidden, hidden_index = i;
    }
    if (hidden > 1) {
      *why = std::to_string(hidden) + " corners hidden (at most one may be occluded)";
      return false;
    }
    const double qa = SignedArea(rc);
    const double ratio = c.area_px / qa;
    if (!(ratio > 0.6 && ratio < 1.15)) {
      std::ostringstream os;
      os << "not a quadrilateral (blob fills " << int(100 * ratio) << "% of the fitted quad)";
      *why = os.str();
      return false;
    }
    // Start at the vertex nearest the top-left.
    int s0 = 0;
    for (int i = 1; i < 4; ++i)
      if (rc[i].sum() < rc[s0].sum()) s0 = i;
    for (int i = 0; i < 4; ++i) {
      quad->corners[i] = rc[(i + s0) % 4];
      quad->ideal_corners[i] = ic[(i + s0) % 4];
    }
    // Side j (corner j → j+1) is the fitted line through both of its corners.
    for (int j = 0; j < 4; ++j) {
      const Eigen::Vector2d& p0 = quad->ideal_corners[j];
      const Eigen::Vector2d& p1 = quad->ideal_corners[(j + 1) % 4];
      int bi = 0;
      double bd = 1e300;
      for (int i = 0; i < 4; ++i) {
        const double d = std::abs(fitted[i].Dist(p0)) + std::abs(fitted[i].Dist(p1));
        if (d < bd) bd = d, bi = i;
      }
      quad->side_points[j] = fitted_points[bi];
    }
    quad->occluded_corner = hidden == 1;
    quad->occluded_index = hidden == 1 ? (hidden_index - s0 + 4) % 4 : -1;
    quad->area_px = qa;
    quad->centroid = {c.centroid.x, c.centroid.y};
    return true;
  }

  RectVerticesOptions p_;
  ColorSpec color_;
};

}  // namespace

ParamSchema RectVerticesSchema() { return SchemaFor<RectVerticesOptions>(); }

std::unique_ptr<FeatureDetector> MakeRectVertices(const Value& params) {
  return std::make_unique<RectVertices>(
      OptionsFromValue<RectVerticesOptions>(params, "feature_detector/rect_vertices"));
}

}  // namespace vgrasp::perception
