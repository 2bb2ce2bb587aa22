// See sim_cameras.h.
#include "sim_cameras.h"

namespace vgrasp::cli {

Value WithSimCameras(Value scenario, const std::vector<std::string>& cameras) {
  Value sim = scenario.Find("sim") ? scenario.At("sim") : Value::Map();
  Value list = Value::List();
  for (const auto& c : cameras) list.Append(Value(c));
  sim.Set("cameras", list);
  scenario.Set("sim", sim);
  return scenario;
}

}  // namespace vgrasp::cli
