#include "cmd_measure_bench.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "cmd_measure_input.h"
#include "subcommand.h"
#include "vgrasp/error.h"
#include "vgrasp/math/statistics.h"

namespace vgrasp::cli {
namespace {

struct Column {
  const char* name;
  std::vector<double> us;
  double Mean() const {
    double s = 0;
    for (double x : us) s += x;
    return us.empty() ? 0 : s / us.size();
  }
};

Value ColumnValue(const Column& c) {
  Value v = Value::Map();
  v.Set("mean_us", c.Mean());
  v.Set("median_us", c.us.empty() ? 0.0 : Quantile(c.us, 0.5));
  v.Set("p90_us", c.us.empty() ? 0.0 : Quantile(c.us, 0.9));
  v.Set("min_us", c.us.empty() ? 0.0 : *std::min_element(c.us.begin(), c.us.end()));
  return v;
}

}  // namespace

int RunRectangleBench(const std::vector<std::pair<std::string, std::string>>& pairs, const StereoRig& rig,
                      const RectanglePipeline& pipeline, int repeat, bool json) {
  // Decoding (and the copy into vgrasp::Image) happens here, outside the timing.
  std::vector<Image> left, right;
  for (const auto& [l, r] : pairs) {
    const cv::Mat L = ReadImage(l, &rig.left(), "left"), R = ReadImage(r, &rig.right(), "right");
    CheckNotIdentical(L, R, l, r);
    left.push_back(WrapImage(L));
    right.push_back(WrapImage(R));
  }
  Column detect{"detect (both images)", {}}, estimate{"estimate", {}}, compute{"compute (detect + estimate)", {}},
      cpu{"compute, thread CPU time", {}};
  int failed = 0;
  for (int k = 0; k < repeat; ++k) {
    for (size_t i = 0; i < pairs.size(); ++i) {
      PipelineTiming t;
      try {
        pipeline.Run(left[i], &right[i], pairs[i].first, pairs[i].second, &t);
      } catch (const Error&) {
        ++failed;  // (its time is not counted)
        continue;
      }
      detect.us.push_back(t.detect_us);
      estimate.us.push_back(t.estimate_us);
      compute.us.push_back(t.compute_us);
      cpu.us.push_back(t.cpu_us);
    }
  }
  const double per_s = compute.Mean() > 0 ? 1e6 / compute.Mean() : 0;
  const double cpu_per_s = cpu.Mean() > 0 ? 1e6 / cpu.Mean() : 0;
  if (json) {
    Value b = Value::Map();
    b.Set("pairs", static_cast<int64_t>(pairs.size()));
    b.Set("repeat", static_cast<int64_t>(repeat));
    b.Set("failed", static_cast<int64_t>(failed));
    b.Set("estimator", pipeline.estimator_name());
    b.Set("detect", ColumnValue(detect));
    b.Set("estimate", ColumnValue(estimate));
    b.Set("compute", ColumnValue(compute));
    b.Set("compute_cpu", ColumnValue(cpu));
    b.Set("pairs_per_s", per_s);
    b.Set("pairs_per_cpu_s", cpu_per_s);
    Value out = Value::Map();
    out.Set("bench", b);
    PrintJson(out);
  } else {
    std::printf("%zu pairs x %d, estimator %s, %d failed (not timed); microseconds per pair:\n\n", pairs.size(),
                repeat, pipeline.estimator_name().c_str(), failed);
    std::printf("| stage | mean | median | p90 | min |\n|---|---|---|---|---|\n");
    for (const Column* c : {&detect, &estimate, &compute, &cpu}) {
      if (c->us.empty()) continue;
      std::printf("| %s | %.1f | %.1f | %.1f | %.1f |\n", c->name, c->Mean(), Quantile(c->us, 0.5),
                  Quantile(c->us, 0.9), *std::min_element(c->us.begin(), c->us.end()));
    }
    std::printf("\n%.0f pairs/s (wall), %.0f pairs per CPU second, one thread\n", per_s, cpu_per_s);
  }
  return failed == 0 ? 0 : static_cast<int>(ExitCode::kNotFound);
}

}  // namespace vgrasp::cli
