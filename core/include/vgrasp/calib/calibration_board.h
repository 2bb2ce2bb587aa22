// vgrasp::CalibrationBoard — a planar chessboard target as the user declares it
// (rows × cols INNER corners, square size), in its own frame `pattern`: origin
// at the first inner corner, x along the columns, y along the rows, z = x × y.
// Its pose is never read from the scenario by the pipeline (only the simulator
// knows it). Units: mm.
//
//   CalibrationBoard b = CalibrationBoard::FromScenario(scenario, "headeye");
//   std::vector<Eigen::Vector3d> p_pattern = b.Points();   // index r * cols + c
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp {

struct CalibrationBoard {
  std::string name = "board_0";
  int rows = 6, cols = 9;  // inner corners
  double square_mm = 30;

  // Inner corner (r, c) at index r * cols + c → (c·s, r·s, 0) in the pattern frame.
  std::vector<Eigen::Vector3d> Points() const;
  // The centre of the inner-corner grid, in the pattern frame.
  Eigen::Vector3d Centre() const;

  // The first board of a scenario's world.boards, with the simulator's defaults
  // (plugins/sim/sim_scenario.h, BoardSpec) for missing keys. `spec` names the
  // scenario in the error (Error(kConfig)) when it has no board.
  static CalibrationBoard FromScenario(const Value& scenario, const std::string& spec);
};

}  // namespace vgrasp
