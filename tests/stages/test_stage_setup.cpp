// Stage controllers at engine set-up: a bad parameter of any stage (NaN, out of
// range, wrong type, unknown key) or a task the stage cannot run with is an
// Error(kConfig) naming the key, raised while the Engine is constructed — the
// backend has not been observed nor commanded. Also the typed task target and
// the blackboard hand-off between coarse alignment and grasping.
#include <gtest/gtest.h>

#include <fstream>

#include "../engine/fake_robot.h"
#include "stage_harness.h"
#include "stages.h"
#include "test_util.h"
#include "vgrasp/control/task_target.h"
#include "vgrasp/engine/engine.h"
#include "vgrasp/io/pose_value.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"

namespace vgrasp {
namespace {

// Counts what the engine asks of the robot (the counters outlive the backend,
// which the throwing Engine constructor destroys).
struct BackendCalls {
  int observe = 0, apply = 0;
};
class CountingBackend : public testing::FakeBackend {
 public:
  explicit CountingBackend(BackendCalls* calls) : calls_(calls) {}
  Observation Observe() override {
    ++calls_->observe;
    return FakeBackend::Observe();
  }
  void Apply(const Command& c) override {
    ++calls_->apply;
    FakeBackend::Apply(c);
  }

 private:
  BackendCalls* calls_;
};

// Perception that sees nothing: set-up only needs the components to exist.
class BlindDetector : public FeatureDetector {
 public:
  Features Detect(const Image&, const CameraModel*) const override { return {}; }
};
class BlindEstimator : public PoseEstimator {
 public:
  PoseEstimate Estimate(const RectangleObservation&) const override { return {}; }
};

const char* kTask = R"({
  target: {mark_size_mm: [100, 100],
           pregrasp: {left: {p_mm: [-150, 0, -69], rpy_deg: [0, 0, 90]}, right: {p_mm: [150, 0, -69]}}},
  f_star: {left: {u: 300, v: 240, s: 12000, theta_rad: 1.57, normal_in_cam: [0, 0, 1]},
           right: {u: 300, v: 240, s: 12000, theta_rad: 1.57, normal_in_cam: [0, 0, 1]}}})";

// An engine with one stage of `controller` (from the stages plugin) and `params`.
void MakeEngine(const std::string& controller, const std::string& params, BackendCalls* calls,
                const std::string& task = kTask) {
  static bool loaded = [] {
    Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
    Registry::Default().Load();
    return true;
  }();
  (void)loaded;
  Engine::Setup s;
  s.backend = std::make_unique<CountingBackend>(calls);
  s.model = testing::FakeModel();
  s.stages = ParseStageSpecs(ParseYaml("[{name: s, controller: " + controller + ", params: " + params + "}]"));
  s.task = ParseYaml(task);
  s.make_component = [](const std::string& kind, const std::string&, const Value&) -> std::unique_ptr<Component> {
    if (kind == kind::kFeatureDetector) return std::make_unique<BlindDetector>();
    return std::make_unique<BlindEstimator>();
  };
  Engine engine(std::move(s));
}

struct BadParam {
  std::string controller;
  std::string params;  // YAML map
  std::string key;     // the key the error must name
  std::string what;    // and a word of why
};

std::ostream& operator<<(std::ostream& os, const BadParam& b) { return os << b.controller << " " << b.params; }

class StageSetup : public ::testing::TestWithParam<BadParam> {};

TEST_P(StageSetup, BadParameterIsAConfigErrorNamingTheKeyBeforeAnyCommand) {
  const BadParam& b = GetParam();
  BackendCalls calls;
  try {
    MakeEngine(b.controller, b.params, &calls);
    FAIL() << "accepted " << b.params;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig) << e.what();
    EXPECT_NE(std::string(e.what()).find("'" + b.key + "'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(b.what), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls.observe, 0);
  EXPECT_EQ(calls.apply, 0);
}

// Per stage controller kind: NaN, out of range, wrong type, unknown key.
INSTANTIATE_TEST_SUITE_P(
    EveryStage, StageSetup,
    ::testing::Values(
        BadParam{"search", "{min_area_px: .nan}", "min_area_px", "finite"},
        BadParam{"search", "{confirm_frames: 0}", "confirm_frames", "found 0"},
        BadParam{"search", "{scan_tilts_rad: fast}", "scan_tilts_rad", "number list"},
        BadParam{"search", "{scan_tilt_rad: [0]}", "scan_tilt_rad", "unknown"},
        BadParam{"approach", "{min_area_px: .nan}", "min_area_px", "finite"},
        BadParam{"approach", "{filter: 1.5}", "filter", "(0, 1]"},
        BadParam{"approach", "{gain: high}", "gain", "number"},
        BadParam{"approach", "{stop_distance: 2000}", "stop_distance", "unknown"},
        BadParam{"coarse_align", "{standoff_mm: .nan}", "standoff_mm", "finite"},
        BadParam{"coarse_align", "{settle_samples: 0}", "settle_samples", "found 0"},
        BadParam{"coarse_align", "{quad_detector: [rect_vertices]}", "quad_detector", "string"},
        BadParam{"coarse_align", "{quad_detector_param: {color: red}}", "quad_detector_param", "unknown"},
        BadParam{"precise_align", "{depth_mm: .nan}", "depth_mm", "finite"},
        BadParam{"precise_align", "{gains: [1, 1, 1]}", "gains", "4"},
        BadParam{"precise_align", "{tilt_control: 1}", "tilt_control", "bool"},
        BadParam{"precise_align", "{tilt: false}", "tilt", "unknown"},
        BadParam{"grasp", "{max_force_n: .nan}", "max_force_n", "finite"},
        BadParam{"grasp", "{turn_rate_rad_s: -0.25}", "turn_rate_rad_s", "> 0"},
        BadParam{"grasp", "{compliant: maybe}", "compliant", "bool"},
        BadParam{"grasp", "{turn_angle: 30}", "turn_angle", "unknown"},
        BadParam{"grasp", "{approach_axis_in_hand: [0, 0, 0]}", "approach_axis_in_hand", "zero"}));

TEST(StageSetup, DefaultParametersAreAccepted) {
  for (const char* c : {"search", "approach", "coarse_align", "precise_align", "grasp"}) {
    BackendCalls calls;
    EXPECT_NO_THROW(MakeEngine(c, "{}", &calls)) << c;
  }
}

TEST(StageSetup, SchemaDefaultsAreTheOptionsDefaults) {
  // The schema is generated from the options struct: what `vgrasp plugins`
  // prints is what a stage without params runs with.
  const Value approach = SchemaFor<stages::ApproachOptions>().Validate(Value::Map(), "approach");
  EXPECT_EQ(approach.At("gain").AsDouble(), stages::ApproachOptions().gain);
  EXPECT_EQ(approach.At("detector").AsString(), "color_marks");
  const Value grasp = SchemaFor<stages::GraspOptions>().Validate(Value::Map(), "grasp");
  EXPECT_EQ(grasp.At("force_gain_mm_s_per_n").AsDouble(), stages::TurnGains().force_gain);
}

TEST(StageSetup, CoarseAlignWithoutPregraspOfAnArmInUseNamesTheKey) {
  BackendCalls calls;
  try {
    MakeEngine("coarse_align", "{}", &calls, "{target: {mark_size_mm: [100, 100], pregrasp: {left: {}}}}");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("task.target.pregrasp.right"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("task.target.pregrasp.left"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls.apply, 0);
}

TEST(StageSetup, PreciseAlignWithoutFStarFailsAtSetUp) {
  BackendCalls calls;
  try {
    MakeEngine("precise_align", "{}", &calls, "{target: {}}");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("no desired features f*"), std::string::npos) << e.what();
  }
  EXPECT_EQ(calls.observe, 0);
}

TEST(StageSetup, BadTaskTargetFailsAtSetUpNamingTheKey) {
  BackendCalls calls;
  EXPECT_THROW(MakeEngine("search", "{}", &calls, "{target: {mark_size_mm: [100, .nan]}}"), Error);
  EXPECT_EQ(calls.observe, 0);
}

// The issue's example through the CLI: a NaN min_area_px on approach used to be
// accepted and abort the run 2 s later; now `vgrasp run` stops with exit 3
// before any stage is entered.
TEST(StageSetup, CliRunRefusesANanParameterBeforeTheFirstStage) {
  testing::TempDir dir;
  std::string text = *EmbeddedResource("scenarios/valve.yaml");
  const std::string from = "params: {detector_params: {color: red}, stop_distance_mm: 2000}";
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "params: {detector_params: {color: red}, min_area_px: .nan}");
  std::ofstream(dir / "nan.yaml") << text;
  const auto r = testing::RunCli("run " + (dir / "nan.yaml") + " --json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("stage_controller/approach: parameter 'min_area_px' must be a finite number"),
            std::string::npos) << r.err;
  EXPECT_NE(r.err.find("nan.yaml:"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("stage_entered"), std::string::npos) << r.out;
}

// --- TaskTarget: parsed once, every problem named.

TEST(TaskTarget, ReadsSizePregraspAndAxisPoint) {
  const Value v = ParseYaml(R"({mark_size_mm: [100, 80], axis_point_in_valve_mm: [0, 0, 40],
                                pregrasp: {left: {p_mm: [-150, 0, -69], rpy_deg: [0, 0, 90]}}})");
  const TaskTarget t = TaskTarget::FromValue(&v);
  ASSERT_TRUE(t.mark_size_mm);
  EXPECT_EQ(t.mark_area_mm2(), 8000);
  ASSERT_TRUE(t.p_valve_axis);
  EXPECT_EQ(t.p_valve_axis->z(), 40);
  ASSERT_TRUE(t.T_valve_pregrasp[0]);
  EXPECT_FALSE(t.T_valve_pregrasp[1]);
  // Rz(90°): the hand's x along the valve's y.
  EXPECT_NEAR((t.T_valve_pregrasp[0]->linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0, 1e-12);
  EXPECT_EQ(t.T_valve_pregrasp[0]->translation(), Eigen::Vector3d(-150, 0, -69));
}

TEST(TaskTarget, AbsentTargetIsEmpty) {
  const TaskTarget t = TaskTarget::FromValue(nullptr);
  EXPECT_FALSE(t.mark_size_mm);
  EXPECT_EQ(t.mark_area_mm2(), 0);
}

TEST(TaskTarget, EveryProblemIsNamed) {
  const Value v = ParseYaml(R"({mark_size_mm: [100, -5], axis_point_in_valve_mm: [0, 0],
                                pregrasp: {left: {xyz: [1, 2, 3]}, middle: {}}, colour: red})",
                            "scenario.yaml");
  try {
    TaskTarget::FromValue(&v);
    FAIL();
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_EQ(e.problems().size(), 5u) << m;
    EXPECT_NE(m.find("task.target.mark_size_mm: "), std::string::npos) << m;
    EXPECT_NE(m.find("must be > 0"), std::string::npos) << m;
    EXPECT_NE(m.find("task.target.axis_point_in_valve_mm: expected 3 numbers"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown pose key 'xyz' (valid: p_mm, rpy_deg)"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown arm 'middle'"), std::string::npos) << m;
    EXPECT_NE(m.find("unknown key 'colour'"), std::string::npos) << m;
    EXPECT_NE(m.find("scenario.yaml"), std::string::npos) << m;
  }
}

TEST(PoseValue, ShorthandIsStrictAndMatricesPass) {
  const Transform T = ReadPose(ParseYaml("{p_mm: [1, 2, 3], rpy_deg: [0, 90, 0]}"));
  EXPECT_NEAR((T.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);  // Ry(90°)
  EXPECT_EQ(T.translation(), Eigen::Vector3d(1, 2, 3));
  EXPECT_TRUE(ReadPose(ParseYaml("{}")).isApprox(Transform::Identity()));
  const Transform M = ReadPose(ParseYaml("[[1, 0, 0, 5], [0, 1, 0, 6], [0, 0, 1, 7], [0, 0, 0, 1]]"));
  EXPECT_EQ(M.translation(), Eigen::Vector3d(5, 6, 7));
  EXPECT_THROW(ReadPose(ParseYaml("{p_mm: [1, 2]}")), Error);
  EXPECT_THROW(ReadPose(ParseYaml("{p_mm: [1, 2, .nan]}")), Error);
  try {
    ReadPose(ParseYaml("{p_mm: [1, 2, 3], rpy: [0, 0, 0]}"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kConfig);
    EXPECT_NE(std::string(e.what()).find("unknown pose key 'rpy'"), std::string::npos) << e.what();
  }
}

// --- The blackboard: coarse alignment's valve pose is what grasping turns about.

TEST(StageBlackboard, CoarseAlignHandsTheSettledValvePoseToGrasp) {
  testing::StageHarness coarse("coarse_align", ParseYaml("{quad_detector_params: {color: red}, "
                                                         "wrist_detector_params: {color: green}, standoff_mm: 700, green_area_px: 1e9}"));
  coarse.SetTask(ParseYaml(R"({target: {mark_size_mm: [100, 100],
    pregrasp: {left: {p_mm: [-150, 0, -150]}, right: {p_mm: [150, 0, -150]}}}})"));
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // mark facing the robot: x right, y down, z away (+x world)
  coarse.world.T_world_rect = MakeTransform(R, Eigen::Vector3d(1500, 200, 100));
  coarse.Enter();
  ASSERT_EQ(coarse.RunUntilDone(60).status.state, StageState::kDone);
  const StageBlackboard& board = coarse.ctx().blackboard();
  ASSERT_TRUE(board.T_world_valve && board.T_base_valve);
  // The fake estimator is exact: the settled valve frame is the mark's.
  EXPECT_LT(ComparePoses(*board.T_world_valve, coarse.world.T_world_rect).translation_mm, 1e-6);
  EXPECT_LT(ComparePoses(*board.T_world_valve, coarse.world.T_world_rect).rotation_rad, 1e-6);
  // Its telemetry frame: the base-frame pose, preferred to the world one.
  const auto frames = board.BelievedFrames(Transform::Identity());
  ASSERT_EQ(frames.count("valve"), 1u);
  EXPECT_TRUE(frames.at("valve").isApprox(*board.T_base_valve));

  // Grasp without it is refused; with it, the head cameras' axis is that pose.
  testing::StageHarness grasp("grasp", ParseYaml("{axis_from_hands: false}"));
  EXPECT_THROW(grasp.Enter(), Error);
  grasp.ctx().blackboard() = board;
  grasp.Enter();
  EXPECT_EQ(grasp.ctx().blackboard().grasp_axis_source.value_or(""), "head cameras (coarse_align)");
}

}  // namespace
}  // namespace vgrasp
