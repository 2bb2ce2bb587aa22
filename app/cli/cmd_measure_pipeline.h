// `vgrasp measure rectangle`: the perception pipeline on decoded images —
// rect_vertices on each image, then the pose estimator — timed per stage, and
// its result as the documented JSON object (docs/cli.md).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "vgrasp/camera/stereo_rig.h"
#include "vgrasp/image.h"
#include "vgrasp/io/value.h"
#include "vgrasp/perception/feature_detector.h"
#include "vgrasp/perception/pose_estimator.h"

namespace vgrasp::cli {

// Microseconds of one pair: detection in both images, the estimator, and their
// sum (wall clock; thread CPU time of the same span in cpu_us).
struct PipelineTiming {
  double detect_us = 0, estimate_us = 0, compute_us = 0, cpu_us = 0;
};

struct PipelineOptions {
  double width_mm = 100, height_mm = 100;
  bool stereo = false;
  std::string color = "red";
  std::string estimator;     // empty: shape_ml_stereo (stereo) / shape_ml
  bool pick_unique = true;   // more than one mark is an error
};

class RectanglePipeline {
 public:
  RectanglePipeline(const StereoRig& rig, const PipelineOptions& o);

  // Detects in both images and estimates. Error(kNotFound) naming the file
  // when a mark is missing (or not unique), Error(kDegenerate) without a pose.
  PoseEstimate Run(const Image& left, const Image* right, const std::string& left_file,
                   const std::string& right_file, PipelineTiming* timing) const;
  // The estimator alone on given corners (no detection).
  PoseEstimate RunOnQuads(const Quad& left, const std::optional<Quad>& right, PipelineTiming* timing) const;

  Value ToValue(const PoseEstimate& e, const PipelineTiming& t) const;
  const std::string& estimator_name() const { return estimator_name_; }

 private:
  Quad Detect(const Image& img, const CameraModel& cam, const std::string& file) const;
  PoseEstimate Estimate(RectangleObservation obs, const std::string& file, PipelineTiming* t) const;

  const StereoRig& rig_;
  PipelineOptions o_;
  std::unique_ptr<FeatureDetector> detector_;
  std::unique_ptr<PoseEstimator> estimator_;
  std::string estimator_name_;
};

// Thread CPU time in microseconds (for timings on a shared machine).
double ThreadCpuUs();

}  // namespace vgrasp::cli
