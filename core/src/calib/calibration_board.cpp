// See vgrasp/calib/calibration_board.h.
#include "vgrasp/calib/calibration_board.h"

#include "vgrasp/error.h"

namespace vgrasp {

std::vector<Eigen::Vector3d> CalibrationBoard::Points() const {
  std::vector<Eigen::Vector3d> points;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) points.emplace_back(c * square_mm, r * square_mm, 0.0);
  return points;
}

Eigen::Vector3d CalibrationBoard::Centre() const {
  return Eigen::Vector3d((cols - 1) * square_mm / 2, (rows - 1) * square_mm / 2, 0);
}

CalibrationBoard CalibrationBoard::FromScenario(const Value& scenario, const std::string& spec) {
  const Value* world = scenario.Find("world");
  const Value* boards = world ? world->Find("boards") : nullptr;
  if (!boards || !boards->IsList() || boards->size() == 0)
    throw Error(ExitCode::kConfig,
                "scenario '" + spec + "' has no calibration board (world.boards); see resources/scenarios/headeye.yaml",
                world ? world->where() : scenario.where());
  const Value& b = (*boards)[0];
  CalibrationBoard board;
  board.name = b.GetString("name", board.name);
  board.rows = static_cast<int>(b.GetInt("rows", board.rows));
  board.cols = static_cast<int>(b.GetInt("cols", board.cols));
  board.square_mm = b.GetDouble("square", board.square_mm);
  return board;
}

}  // namespace vgrasp
