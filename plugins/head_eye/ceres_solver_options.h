// Internal to the head_eye plugin: the Ceres settings its solves share.
#pragma once

#include <ceres/solver.h>

namespace vgrasp::head_eye {

// Dense QR, single thread, silent, tolerances near machine precision (the
// problems are small; exact data must converge to ~1e-9).
inline void TightOptions(ceres::Solver::Options* o, int max_iterations) {
  o->linear_solver_type = ceres::DENSE_QR;
  o->max_num_iterations = max_iterations;
  o->function_tolerance = 1e-16;
  o->gradient_tolerance = 1e-16;
  o->parameter_tolerance = 1e-14;
  o->logging_type = ceres::SILENT;
  o->num_threads = 1;
}

}  // namespace vgrasp::head_eye
