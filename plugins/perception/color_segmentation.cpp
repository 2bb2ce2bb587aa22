#include "color_segmentation.h"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

namespace vgrasp::perception {
namespace {

struct LabelBox {
  int area = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int64_t sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;  // raw moments (ROI pixels)
  cv::Rect rect() const { return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1); }
};

// Labels + per-label area and bounding box (+ raw moments when `moments`).
// (connectedComponentsWithStats is ~8x slower than labelling alone on these
// small images.) The statistics are accumulated per RUN of one label along a
// row, in closed form (exact integer sums, so the same numbers as summing
// pixel by pixel); background stretches are skipped eight pixels at a time.
std::vector<LabelBox> Label(const cv::Mat& mask, cv::Mat* labels, bool moments) {
  const int n = cv::connectedComponents(mask, *labels, 8, CV_32S, cv::CCL_GRANA);
  std::vector<LabelBox> box(static_cast<size_t>(n));
  const int cols = labels->cols;
  // Σ_{k=0}^{u} k and Σ k² (u ≥ −1).
  auto s1 = [](int64_t u) { return u * (u + 1) / 2; };
  auto s2 = [](int64_t u) { return u * (u + 1) * (2 * u + 1) / 6; };
  for (int v = 0; v < labels->rows; ++v) {
    const int* row = labels->ptr<int>(v);
    const uint8_t* m = mask.ptr<uint8_t>(v);
    int u = 0;
    while (u < cols) {
      if (u + 8 <= cols) {
        uint64_t w;
        std::memcpy(&w, m + u, 8);
        if (w == 0) {
          u += 8;
          continue;
        }
      }
      const int l = row[u];
      if (l == 0) {
        ++u;
        continue;
      }
      int e = u + 1;
      while (e < cols && row[e] == l) ++e;
      // run [u, e) of label l
      LabelBox& b = box[static_cast<size_t>(l)];
      const int64_t cnt = e - u;
      b.area += static_cast<int>(cnt);
      if (moments) {
        const int64_t su = s1(e - 1) - s1(u - 1), suu = s2(e - 1) - s2(u - 1);
        b.sx += su;
        b.sy += cnt * v;
        b.sxx += suu;
        b.sxy += su * v;
        b.syy += cnt * v * v;
      }
      b.x0 = std::min(b.x0, u);
      b.x1 = std::max(b.x1, e - 1);
      b.y0 = std::min(b.y0, v);
      b.y1 = std::max(b.y1, v);
      u = e;
    }
  }
  return box;
}

}  // namespace

double ColorSpec::HueCentreDeg() const {
  double hi = hue_hi_deg;
  if (hue_lo_deg > hi) hi += 360;
  double c = 0.5 * (hue_lo_deg + hi);
  return std::fmod(c, 360.0);
}

ColorSpec ColorSpec::From(const ColorOptions& o) {
  ColorSpec c;
  c.name = o.color;
  if (c.name == "red") c.hue_lo_deg = 340, c.hue_hi_deg = 20;
  if (c.name == "green") c.hue_lo_deg = 80, c.hue_hi_deg = 160;
  if (c.name == "blue") c.hue_lo_deg = 190, c.hue_hi_deg = 250;
  if (o.hue_deg.size() == 2) {  // (validated by ColorOptions::Check)
    c.hue_lo_deg = o.hue_deg[0];
    c.hue_hi_deg = o.hue_deg[1];
  }
  c.sat_min = o.sat_min;
  c.val_min = o.val_min;
  return c;
}

namespace {

// HSV membership of one BGR pixel, with OpenCV's 8-bit definitions
// (V = max, S = 255·(max − min)/max) and the hue in degrees [0, 360). Grey
// pixels are rejected before the hue is computed: that early exit is why this
// beats cvtColor + inRange on our (mostly unsaturated) scenes.
struct HsvTest {
  explicit HsvTest(const ColorSpec& c)
      : lo(static_cast<float>(c.hue_lo_deg)), hi(static_cast<float>(c.hue_hi_deg)), wrap(c.hue_lo_deg > c.hue_hi_deg),
        sat_min(c.sat_min), val_min(c.val_min) {}
  bool operator()(const uint8_t* p) const {
    const int b = p[0], g = p[1], r = p[2];
    const int v = std::max(r, std::max(g, b));
    if (v < val_min || v == 0) return false;
    const int mn = std::min(r, std::min(g, b));
    const int d = v - mn;
    if (d * 255 < sat_min * v) return false;
    if (d == 0) return false;
    // hue·d (no division): OpenCV's sector formulas multiplied through by d.
    int hd;
    if (v == r) hd = 60 * (g - b);
    else if (v == g) hd = 120 * d + 60 * (b - r);
    else hd = 240 * d + 60 * (r - g);
    if (hd < 0) hd += 360 * d;
    const float lo_d = lo * d, hi_d = hi * d, h = static_cast<float>(hd);
    return wrap ? (h >= lo_d || h <= hi_d) : (h >= lo_d && h <= hi_d);
  }
  float lo, hi;
  bool wrap;
  int sat_min, val_min;
};

// HsvTest through a 32x32x32 table of BGR bins (8 levels each): a bin whose 512
// colours are all in (all out) answers at once; only the "mixed" bins on the
// threshold surfaces fall back to the exact test. The table is built by
// evaluating HsvTest itself, so the answer is HsvTest's for every colour
// (checked exhaustively over all 2^24 colours by perception_color_lut).
class HsvLut {
 public:
  enum : uint8_t { kOut = 0, kIn = 1, kMixed = 2 };
  explicit HsvLut(const ColorSpec& c) : exact_(c), bins_(size_t(1) << 15) {
    uint8_t p[3];
    for (int b0 = 0; b0 < 256; b0 += 8)
      for (int g0 = 0; g0 < 256; g0 += 8)
        for (int r0 = 0; r0 < 256; r0 += 8) {
          uint8_t& state = bins_[Index(b0, g0, r0)];
          // Sound shortcut for the (many) dark or grey bins: every colour has
          // v <= vmax, v >= vlow and d <= dmax, so either bound rejects it.
          const int vlow = std::max(b0, std::max(g0, r0)), vmax = vlow + 7;
          const int dmax = vmax - std::min(b0, std::min(g0, r0));
          if (vmax < exact_.val_min || dmax * 255 < exact_.sat_min * vlow) {
            state = kOut;
            continue;
          }
          int in = 0, total = 0;
          for (int b = b0; b < b0 + 8 && (in == 0 || in == total); ++b)
            for (int g = g0; g < g0 + 8; ++g)
              for (int r = r0; r < r0 + 8; ++r) {
                p[0] = uint8_t(b), p[1] = uint8_t(g), p[2] = uint8_t(r);
                in += exact_(p) ? 1 : 0;
                ++total;
              }
          state = in == 0 ? kOut : (in == 512 ? kIn : kMixed);
        }
  }
  static int Index(int b, int g, int r) { return ((b >> 3) << 10) | ((g >> 3) << 5) | (r >> 3); }
  bool operator()(const uint8_t* p) const {
    const uint8_t s = bins_[static_cast<size_t>(Index(p[0], p[1], p[2]))];
    if (s != kMixed) return s == kIn;
    return exact_(p);
  }
  const HsvTest& exact() const { return exact_; }

 private:
  HsvTest exact_;
  std::vector<uint8_t> bins_;
};

// One table per colour parameter set, built on first use (~35 ms on the 2-core
// VM; the detectors' constructors call PrepareColor) and kept for the process.
const HsvLut& LutFor(const ColorSpec& c) {
  using Key = std::tuple<double, double, int, int>;
  const Key key(c.hue_lo_deg, c.hue_hi_deg, c.sat_min, c.val_min);
  thread_local const HsvLut* last = nullptr;
  thread_local Key last_key;
  if (last && last_key == key) return *last;
  static std::mutex mu;
  static std::map<Key, std::unique_ptr<HsvLut>> cache;
  std::lock_guard<std::mutex> lock(mu);
  auto& slot = cache[key];
  if (!slot) slot = std::make_unique<HsvLut>(c);
  last = slot.get();
  last_key = key;
  return *last;
}

}  // namespace

bool InColorExact(const ColorSpec& c, const uint8_t* bgr) { return HsvTest(c)(bgr); }
bool InColorFast(const ColorSpec& c, const uint8_t* bgr) { return LutFor(c)(bgr); }
void PrepareColor(const ColorSpec& c) { LutFor(c); }

void ColorMask(const cv::Mat& bgr, const ColorSpec& c, cv::Mat* mask) {
  const HsvLut& test = LutFor(c);
  mask->create(bgr.rows, bgr.cols, CV_8U);
  for (int v = 0; v < bgr.rows; ++v) {
    const uint8_t* in = bgr.ptr<uint8_t>(v);
    uint8_t* out = mask->ptr<uint8_t>(v);
    for (int u = 0; u < bgr.cols; ++u) out[u] = test(in + 3 * u) ? 255 : 0;
  }
}

cv::Mat ColorMask(const cv::Mat& bgr, const ColorSpec& c) {
  cv::Mat mask;
  ColorMask(bgr, c, &mask);
  return mask;
}

void ColorScore(const cv::Mat& bgr, const ColorSpec& c, cv::Mat* out) {
  const double h = c.HueCentreDeg() * M_PI / 180;
  // (B, G, R) weights of the chroma direction of hue h.
  const float wb = static_cast<float>(std::cos(h - 4 * M_PI / 3)), wg = static_cast<float>(std::cos(h - 2 * M_PI / 3)),
              wr = static_cast<float>(std::cos(h));
  out->create(bgr.rows, bgr.cols, CV_32F);
  for (int v = 0; v < bgr.rows; ++v) {
    const uint8_t* in = bgr.ptr<uint8_t>(v);
    float* o = out->ptr<float>(v);
    for (int u = 0; u < bgr.cols; ++u) o[u] = wb * in[3 * u] + wg * in[3 * u + 1] + wr * in[3 * u + 2];
  }
}

cv::Mat ColorScore(const cv::Mat& bgr, const ColorSpec& c) {
  cv::Mat out;
  ColorScore(bgr, c, &out);
  return out;
}

namespace {
__attribute__((noinline)) std::vector<uint8_t>& ScratchBuffer(int slot) {
  thread_local std::vector<uint8_t> buf[kScratchSlots];
  return buf[slot];
}
}  // namespace

cv::Mat ScratchMat(int slot, int rows, int cols, int type) {
  std::vector<uint8_t>& buf = ScratchBuffer(slot);
  const size_t bytes = static_cast<size_t>(rows) * cols * CV_ELEM_SIZE(type);
  if (buf.size() < bytes) buf.resize(std::max(bytes, 2 * buf.size()));
  return cv::Mat(rows, cols, type, buf.data());
}

namespace {
struct CoarseBuffers {
  cv::Mat mask, labels;
};
__attribute__((noinline)) CoarseBuffers& TheCoarseBuffers() {
  thread_local CoarseBuffers b;
  return b;
}
}  // namespace

std::vector<cv::Rect> CoarseRegions(const cv::Mat& bgr, const ColorSpec& c, int step,
                                    double min_area_px, int pad_px, const cv::Rect& valid) {
  const cv::Rect image(0, 0, bgr.cols, bgr.rows);
  const cv::Rect area = valid.area() > 0 ? (valid & image) : image;
  std::vector<cv::Rect> rects;
  if (area.area() <= 0) return rects;
  // Every step-th pixel of every step-th row, tested directly (no resize); only
  // the grid cells whose sample pixel lies in `area` (cells [c0, c1) x [r0, r1)).
  const int c0 = (area.x + step - 1) / step, r0 = (area.y + step - 1) / step;
  const int c1 = std::min(bgr.cols / step, (area.x + area.width + step - 1) / step);
  const int r1 = std::min(bgr.rows / step, (area.y + area.height + step - 1) / step);
  if (c1 <= c0 || r1 <= r0) return rects;
  const HsvLut& test = LutFor(c);
  // Buffers reused across calls (no allocation per frame); fetched through a
  // non-inlined call so the loops below do not recompute the TLS address.
  CoarseBuffers& buf = TheCoarseBuffers();
  cv::Mat& mask = buf.mask;
  cv::Mat& labels = buf.labels;
  mask.create(r1 - r0, c1 - c0, CV_8U);
  for (int v = 0; v < mask.rows; ++v) {
    const uint8_t* in = bgr.ptr<uint8_t>((v + r0) * step);
    uint8_t* out = mask.ptr<uint8_t>(v);
    for (int u = 0; u < mask.cols; ++u) out[u] = test(in + 3 * (u + c0) * step) ? 255 : 0;
  }
  const std::vector<LabelBox> boxes = Label(mask, &labels, false);
  for (size_t i = 1; i < boxes.size(); ++i) {
    if (boxes[i].area * double(step * step) < min_area_px / 4) continue;
    const cv::Rect b = boxes[i].rect() + cv::Point(c0, r0);
    cv::Rect r(b.x * step - pad_px, b.y * step - pad_px, b.width * step + 2 * pad_px + step,
               b.height * step + 2 * pad_px + step);
    rects.push_back(r & area);
  }
  // Merge overlapping regions so a blob is processed once.
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < rects.size() && !merged; ++i) {
      for (size_t j = i + 1; j < rects.size(); ++j) {
        if ((rects[i] & rects[j]).area() > 0) {
          rects[i] |= rects[j];
          rects.erase(rects.begin() + j);
          merged = true;
          break;
        }
      }
    }
  }
  return rects;
}

std::vector<ColorBlob> FineComponents(const cv::Mat& bgr, const cv::Rect& roi, const ColorSpec& c,
                                      int morph_px, double min_area_px) {
  // Mask and labels in reused per-thread buffers (fresh ones cost page faults).
  cv::Mat mask = ScratchMat(kScratchFineMask, roi.height, roi.width, CV_8U);
  ColorMask(bgr(roi), c, &mask);
  if (morph_px > 0) {
    const cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * morph_px + 1, 2 * morph_px + 1));
    cv::morphologyEx(mask, mask, cv::MORPH_OPEN, k);
  }
  cv::Mat labels = ScratchMat(kScratchFineLabels, roi.height, roi.width, CV_32S);
  const std::vector<LabelBox> boxes = Label(mask, &labels, true);
  std::vector<ColorBlob> out;
  for (size_t i = 1; i < boxes.size(); ++i) {
    if (boxes[i].area < min_area_px) continue;
    const cv::Rect b = boxes[i].rect();
    ColorBlob comp;
    comp.mask = (labels(b) == static_cast<int>(i));
    const LabelBox& L = boxes[i];
    const double m00 = L.area, cx = L.sx / m00, cy = L.sy / m00;
    const double mu20 = L.sxx - cx * L.sx, mu02 = L.syy - cy * L.sy, mu11 = L.sxy - cx * L.sy;
    comp.area_px = m00;
    comp.bbox = cv::Rect(b.x + roi.x, b.y + roi.y, b.width, b.height);
    comp.centroid = cv::Point2d(cx + roi.x, cy + roi.y);
    comp.angle_rad = 0.5 * std::atan2(2 * mu11, mu20 - mu02);  // eq. 45's θ
    if (comp.angle_rad <= -M_PI / 2) comp.angle_rad += M_PI;
    out.push_back(std::move(comp));
  }
  return out;
}

}  // namespace vgrasp::perception
