// `vgrasp measure rectangle --pairs LIST --bench`: every pair decoded first,
// then the pipeline alone (detection in both images + the estimator) timed
// over all pairs, `repeat` times; prints a table (or one JSON object).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "cmd_measure_pipeline.h"

namespace vgrasp::cli {

int RunRectangleBench(const std::vector<std::pair<std::string, std::string>>& pairs, const StereoRig& rig,
                      const RectanglePipeline& pipeline, int repeat, bool json);

}  // namespace vgrasp::cli
