// Registers the five stage controllers of the approach-to-grasp task.
#include "stages.h"
#include "vgrasp/plugin/plugin.h"

using namespace vgrasp;
using namespace vgrasp::stages;

VGRASP_PLUGIN("stages", "1.0.0", "The five stages of the approach-to-grasp task (Shen et al. 2007, §5)") {
  plugin.Add<StageController>("search", "look-then-move: head scan and body turns until the red mark is in both head cameras",
                              SearchStage::Schema(), [](const Value& p) { return std::make_unique<SearchStage>(p); });
  plugin.Add<StageController>("approach", "PBVS on the triangulated mark centroid (eq. 42): drive to ~2 m",
                              ApproachStage::Schema(), [](const Value& p) { return std::make_unique<ApproachStage>(p); });
  plugin.Add<StageController>("coarse_align", "body alignment (eq. 43) then arm PBVS to the pre-grasp pose (eq. 44)",
                              CoarseAlignStage::Schema(),
                              [](const Value& p) { return std::make_unique<CoarseAlignStage>(p); });
  plugin.Add<StageController>("precise_align", "IBVS on the wrist camera's green mark, f = (u, v, s, θ) (eq. 45–46), plus its plane normal (tilt control)",
                              PreciseAlignStage::Schema(),
                              [](const Value& p) { return std::make_unique<PreciseAlignStage>(p); });
  plugin.Add<StageController>("grasp", "force-guided contact, close the gripper, turn the valve (hybrid force/position, compliant)",
                              GraspStage::Schema(), [](const Value& p) { return std::make_unique<GraspStage>(p); });
}
