// Internal to the perception plugin: the typed options of its components
// (vgrasp/plugin/options.h). Each struct carries its defaults in the
// declaration; the schema (`SchemaFor<X>()`) and the parser
// (`OptionsFromValue<X>(params, "kind/name")`) are generated from `Fields()`,
// and every component parses its options once, in its constructor.
#pragma once

#include <string>
#include <vector>

#include "vgrasp/plugin/options.h"

namespace vgrasp::perception {

// The mark colour (colour_segmentation.h turns it into a ColorSpec).
struct ColorOptions {
  std::string color = "red";
  std::vector<double> hue_deg;  // empty: the preset's range
  int sat_min = 90, val_min = 50;
  template <class F>
  void Fields(F& f) {
    f.String("color", color,
             "mark colour preset: red (hue 340-20°), green (80-160°), blue (190-250°), or custom "
             "(then hue_deg is used)",
             {"red", "green", "blue", "custom"});
    f.NumberList("hue_deg", hue_deg,
                 "hue range [lo, hi] in degrees 0-360 (wraps through 0 when lo > hi); overrides the "
                 "preset's range when given",
                 Range::Between(0, 360));
    f.Integer("sat_min", sat_min, "minimum HSV saturation (0-255)", Range::Between(0, 255));
    f.Integer("val_min", val_min, "minimum HSV value (0-255)", Range::Between(0, 255));
  }
  void Check(OptionProblems& p) const {
    if (!hue_deg.empty() && hue_deg.size() != 2) p.Add("hue_deg", "must be [lo, hi]");
    if (color == "custom" && hue_deg.empty()) p.Add("color", "custom needs hue_deg: [lo, hi]");
  }
};

struct ColorMarksOptions {
  ColorOptions color{"green"};
  double min_area_px = 30;
  int morph_px = 1, coarse_step = 4, max_blobs = 8;
  template <class F>
  void Fields(F& f) {
    color.Fields(f);
    f.Number("min_area_px", min_area_px, "smallest blob reported (px)", Range::NonNegative());
    f.Integer("morph_px", morph_px, "opening radius (px) removing speckle; 0 = none", Range::Between(0, 16));
    f.Integer("coarse_step", coarse_step, "subsampling of the first, candidate-finding pass (1 = full resolution)",
              Range::Between(1, 32));
    f.Integer("max_blobs", max_blobs, "report at most this many blobs, largest first", Range::AtLeast(1));
  }
  void Check(OptionProblems& p) const { color.Check(p); }
};

struct RectVerticesOptions {
  ColorOptions color{"red"};
  double min_area_px = 150;
  int morph_px = 1, coarse_step = 4, max_quads = 4;
  double min_boundary_fraction = 0.6, max_edge_rms_px = 0.8, occlusion_px = 4, min_side_px = 8;
  double edge_window_px = 0;
  template <class F>
  void Fields(F& f) {
    color.Fields(f);
    f.Number("min_area_px", min_area_px, "smallest blob considered (px)", Range::NonNegative());
    f.Integer("morph_px", morph_px, "opening radius (px) removing speckle; 0 = none", Range::Between(0, 16));
    f.Integer("coarse_step", coarse_step, "subsampling of the candidate-finding pass (1 = full resolution)",
              Range::Between(1, 32));
    f.Integer("max_quads", max_quads, "report at most this many quadrilaterals, largest first", Range::AtLeast(1));
    f.Number("min_boundary_fraction", min_boundary_fraction,
             "share of the blob boundary that must lie on the four sides", Range::Fraction());
    f.Number("max_edge_rms_px", max_edge_rms_px, "largest RMS of the sub-pixel side fits (px)", Range::Positive());
    f.Number("occlusion_px", occlusion_px, "a corner farther than this from the blob boundary is 'occluded' (px)",
             Range::Positive());
    f.Number("min_side_px", min_side_px, "shortest side accepted (px)", Range::Positive());
    f.Number("edge_window_px", edge_window_px,
             "half-width (px) of an optional second, side-centred edge profile: less noise, slight "
             "inward bias under noise (see rect_vertices.cpp); 0 = one wide pass only",
             Range::Between(0, 3));
  }
  void Check(OptionProblems& p) const { color.Check(p); }
};

// What every pose estimator shares: covariance and flag thresholds.
struct CommonEstimatorOptions {
  double pixel_sigma = 0.3;         // px, for the covariance
  double fronto_parallel_deg = 5;   // flag below this tilt
  double symmetry_margin_deg = 10;  // flag symmetric choices closer than this
  bool sigma_from_residuals = false;
  template <class F>
  void Fields(F& f) {
    f.Number("pixel_sigma", pixel_sigma, "corner noise σ (px) assumed for the covariance", Range::Positive());
    f.Number("fronto_parallel_deg", fronto_parallel_deg,
             "flag near_fronto_parallel when the mark's normal is within this angle of the line of sight",
             Range::Between(0, 90));
    f.Number("symmetry_margin_deg", symmetry_margin_deg,
             "flag symmetry_ambiguous when the runner-up symmetric equivalent is this close to the choice",
             Range::Between(0, 180));
    f.Bool("sigma_from_residuals", sigma_from_residuals,
           "scale the covariance by the a-posteriori corner noise (residual sum of squares over its "
           "degrees of freedom) instead of the fixed pixel_sigma");
  }
};

// shape_constraint and stereo_triangulation: the common options only.
struct PlainEstimatorOptions {
  CommonEstimatorOptions common;
  template <class F>
  void Fields(F& f) {
    common.Fields(f);
  }
};

struct ShapeConstraintStereoOptions {
  CommonEstimatorOptions common;
  bool monocular_fallback = true, refine = true, refine_edges = true;
  int max_iterations = 20;
  template <class F>
  void Fields(F& f) {
    common.Fields(f);
    f.Bool("monocular_fallback", monocular_fallback,
           "with no right quadrilateral, answer from the left camera (flagged)");
    f.Bool("refine", refine, "refine the fused estimate on both images' corner reprojection (Ceres)");
    f.Bool("refine_edges", refine_edges,
           "finally refine on the sides' sub-pixel edge samples (point-to-line) when the detector gave them");
    f.Integer("max_iterations", max_iterations, "Levenberg-Marquardt iterations of the refinement",
              Range::AtLeast(1));
  }
};

struct IppeOptions {
  CommonEstimatorOptions common;
  double ambiguity_px = 0.3;
  template <class F>
  void Fields(F& f) {
    common.Fields(f);
    f.Number("ambiguity_px", ambiguity_px,
             "flag 'ambiguous' when the second planar solution reprojects within this many px of the first",
             Range::NonNegative());
  }
};

// shape_ml (one camera) and shape_ml_stereo: the chapter's closed form as the
// start, then maximum likelihood on the sides' edge samples (or the corners).
struct ShapeMlOptions {
  CommonEstimatorOptions common;
  bool use_edges = true;
  int max_iterations = 20;
  double ambiguity_px = 0.3;
  template <class F>
  void Fields(F& f) {
    common.Fields(f);
    f.Bool("use_edges", use_edges,
           "fit the sides' sub-pixel edge samples when the detector gave them (else the corners)");
    f.Integer("max_iterations", max_iterations, "Levenberg-Marquardt iterations", Range::AtLeast(1));
    f.Number("ambiguity_px", ambiguity_px,
             "flag 'ambiguous' when the second planar solution's corner RMS is within this many px of the first",
             Range::NonNegative());
  }
};

struct ShapeMlStereoOptions {
  CommonEstimatorOptions common;
  bool use_edges = true, estimate_edge_offset = false, monocular_fallback = true;
  int max_iterations = 20;
  template <class F>
  void Fields(F& f) {
    common.Fields(f);
    f.Bool("use_edges", use_edges,
           "fit the sides' sub-pixel edge samples when both quads carry them (else the corners)");
    f.Bool("estimate_edge_offset", estimate_edge_offset,
           "estimate, with the pose, a common offset (px) of the detected edges along their outward "
           "normals (a detector's edge bias; stereo makes it observable, at the price of the size's "
           "information on depth); false: the detector is unbiased (rect_vertices is, to 0.007 px)");
    f.Bool("monocular_fallback", monocular_fallback,
           "with no right quadrilateral, answer from the left camera (flagged)");
    f.Integer("max_iterations", max_iterations, "Levenberg-Marquardt iterations", Range::AtLeast(1));
  }
};

}  // namespace vgrasp::perception
