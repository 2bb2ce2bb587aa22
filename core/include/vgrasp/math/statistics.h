// Order statistics over samples (residuals, benchmark errors, trial results).
//
//   double m = vgrasp::Median(errors_mm);          // mean of the two middles when even
//   double p90 = vgrasp::Quantile(errors_mm, 0.9); // linear interpolation between ranks
#pragma once

#include <vector>

namespace vgrasp {

// 0 for an empty vector (callers use it as a robust scale, where 0 means "none").
double Median(std::vector<double> values);
// q in [0, 1], linear interpolation between order statistics; NaN when empty.
double Quantile(std::vector<double> values, double q);

}  // namespace vgrasp
