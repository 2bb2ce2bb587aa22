// Tracking windows: the simulator honours window / wanted / rate hints (pixels
// outside a window are not rendered, inside they equal the whole frame's);
// detections in a window equal the whole frame's; stages::Look requests a
// window around what it found and the whole frame when the target is lost or
// cut by the window; the engine forwards the requests as backend hints.
#include <gtest/gtest.h>

#include "../engine/fake_robot.h"
#include "../sim/facing_valve.h"
#include "sim_backend.h"
#include "stage_common.h"
#include "test_util.h"
#include "vgrasp/engine/engine.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {
namespace {

bool LoadPlugins() { return ::vgrasp::testing::LoadBuildPlugins({{"camera_model", "radial2"}, {"feature_detector", "color_marks"}}); }

// The default scenario with the robot `distance` mm in front of the valve,
// facing it (the red and green marks are in the head cameras' view).
Value NearValve(double distance) {
  Value doc = sim::WithRobotFacingValve(LoadDocument("valve", "scenarios"), distance);
  // Look slightly down at the valve (its hub is below the head).
  Value robot = doc.At("robot");
  robot.Set("neck_q0_deg", Value::List({Value(0.0), Value(-12.0)}));
  doc.Set("robot", robot);
  return doc;
}

std::unique_ptr<sim::SimBackend> MakeSim(const Value& doc) {
  Value params = Value::Map();
  params.Set("scenario", doc);
  return std::make_unique<sim::SimBackend>(params);
}

int64_t NonZeroOutside(const Image& img, const ImageRect& w) {
  int64_t n = 0;
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u)
      if (!w.Contains(u, v))
        for (int k = 0; k < img.channels; ++k) n += img.row(v)[u * img.channels + k] != 0;
  return n;
}

int64_t DifferentInside(const Image& a, const Image& b, const ImageRect& w) {
  int64_t n = 0;
  for (int v = w.y; v < w.y2(); ++v)
    for (int u = w.x * a.channels; u < w.x2() * a.channels; ++u) n += a.row(v)[u] != b.row(v)[u];
  return n;
}

TEST(ImageRect, IntersectUnionGrow) {
  const ImageRect a{10, 20, 30, 40}, b{30, 50, 30, 30};
  EXPECT_EQ(a.Intersect(b), (ImageRect{30, 50, 10, 10}));
  EXPECT_EQ(a.Union(b), (ImageRect{10, 20, 50, 60}));
  EXPECT_EQ(a.Union(ImageRect{}), a);
  EXPECT_TRUE(a.Intersect(ImageRect{100, 100, 5, 5}).empty());
  EXPECT_EQ(a.Grow(5), (ImageRect{5, 15, 40, 50}));
  Image img(64, 48, 3);
  EXPECT_EQ(img.ValidRect(), (ImageRect{0, 0, 64, 48}));
  EXPECT_FALSE(img.windowed());
  img.valid = ImageRect{60, 40, 10, 10};  // clipped to the image
  EXPECT_EQ(img.ValidRect(), (ImageRect{60, 40, 4, 8}));
  EXPECT_TRUE(img.windowed());
}

TEST(SimWindows, RendersOnlyTheWindowAndInsideEqualsTheWholeFrame) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  const Value doc = NearValve(2000);
  auto full = MakeSim(doc), win = MakeSim(doc);
  const ImageRect w1{300, 200, 150, 120};
  CameraHint h;
  h.window = w1;
  win->SetCameraHints({{"head_left", h}});
  Observation of = full->Observe(), ow = win->Observe();
  const Image& a = of.cameras.at("head_left").image;
  const Image& b = ow.cameras.at("head_left").image;
  ASSERT_TRUE(ow.cameras.at("head_left").fresh);
  EXPECT_FALSE(a.windowed());
  EXPECT_EQ(b.ValidRect(), w1);
  EXPECT_EQ(NonZeroOutside(b, w1), 0);
  EXPECT_EQ(DifferentInside(a, b, w1), 0);  // same rays, anti-aliasing and noise: bit-identical
  // The window is real content (the valve is there), not a blank region.
  EXPECT_GT(NonZeroOutside(a, ImageRect{}), 0);
  // Cameras without a hint are whole.
  EXPECT_FALSE(ow.cameras.at("head_right").image.windowed());
  EXPECT_EQ(DifferentInside(of.cameras.at("head_right").image, ow.cameras.at("head_right").image,
                            ImageRect{0, 0, 768, 576}), 0);

  // Next frames with another window: pooled buffers are reused, and what the
  // earlier window wrote outside the new one is cleared.
  const ImageRect w2{100, 50, 90, 80};
  h.window = w2;
  win->SetCameraHints({{"head_left", h}});
  for (int k = 0; k < 3; ++k) {
    of = Observation();
    ow = Observation();
    for (int i = 0; i < 4; ++i) full->Advance(0.01), win->Advance(0.01);
    of = full->Observe();
    ow = win->Observe();
    ASSERT_TRUE(ow.cameras.at("head_left").fresh);
    const Image& c = ow.cameras.at("head_left").image;
    EXPECT_EQ(c.ValidRect(), w2);
    EXPECT_EQ(NonZeroOutside(c, w2), 0) << "frame " << k;
    EXPECT_EQ(DifferentInside(of.cameras.at("head_left").image, c, w2), 0) << "frame " << k;
  }
}

// The simulator's lazy ray tables (rays per tile on first use) give exactly the
// images of the eager table, whole and windowed, with the pixel noise on.
TEST(SimWindows, LazyRayTableRendersTheEagerTablesImages) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  auto sim = MakeSim(NearValve(1500));
  const sim::Scene scene = sim->BuildScene();
  const CameraModel& cam = *sim->scenario().robot.head_left;
  const sim::RayTable eager = sim::RayTable::Build(cam, 4);
  const std::shared_ptr<const sim::RayTable> lazy = sim::RayTable::BuildLazy(cam, 4);
  const Transform T = sim->T_world_camera("head_left");
  sim::RenderOptions opt;
  opt.noise_sigma = 1.5;
  opt.seed = 11;
  opt.frame_index = 3;
  // A window first (the lazy table then has only its tiles), then whole frames.
  opt.window = ImageRect{250, 150, 200, 160};
  const Image lw = sim::Render(scene, *lazy, T, opt), ew = sim::Render(scene, eager, T, opt);
  EXPECT_EQ(lw.ValidRect(), opt.window);
  EXPECT_EQ(DifferentInside(lw, ew, opt.window), 0);
  opt.window = ImageRect{};
  const Image a = sim::Render(scene, *lazy, T, opt), b = sim::Render(scene, eager, T, opt);
  EXPECT_EQ(DifferentInside(a, b, ImageRect{0, 0, a.width, a.height}), 0);
  EXPECT_EQ(DifferentInside(a, ew, ImageRect{250, 150, 200, 160}), 0);  // window == whole frame inside
  // The rays themselves agree where the lazy table computed them.
  EXPECT_EQ(lazy->cx[300 * lazy->width + 400], eager.cx[300 * eager.width + 400]);
}

TEST(SimWindows, UnwantedCamerasAreSkippedAndRatesThinned) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  auto sim = MakeSim(NearValve(2000));
  CameraHint off;
  off.wanted = false;
  CameraHint slow;
  slow.min_period_s = 0.2;  // head cameras run at 25 Hz: every 5th slot
  sim->SetCameraHints({{"head_left", off}, {"head_right", slow}, {"wrist_left", off}, {"wrist_right", off}});
  int fresh_left = 0, fresh_right = 0;
  for (int k = 0; k < 100; ++k) {  // 1 s
    const Observation o = sim->Observe();
    fresh_left += o.cameras.at("head_left").fresh;
    fresh_right += o.cameras.at("head_right").fresh;
    sim->Advance(0.01);
  }
  EXPECT_EQ(fresh_left, 0);
  EXPECT_EQ(sim->frames_rendered("head_left"), 0);
  EXPECT_EQ(fresh_right, 5);  // t = 0, 0.2, ..., 0.8 s
  // Hints cleared: back to every camera at its own rate.
  sim->SetCameraHints({});
  int fresh = 0;
  for (int k = 0; k < 100; ++k) {
    fresh += sim->Observe().cameras.at("head_left").fresh;
    sim->Advance(0.01);
  }
  EXPECT_EQ(fresh, 25);
}

// The sighting's blobs/quads and the detector outputs compared exactly.
void ExpectSameFeatures(const Features& a, const Features& b) {
  ASSERT_EQ(a.blobs.size(), b.blobs.size());
  for (size_t i = 0; i < a.blobs.size(); ++i) {
    EXPECT_EQ(a.blobs[i].centroid, b.blobs[i].centroid);
    EXPECT_EQ(a.blobs[i].area_px, b.blobs[i].area_px);
    EXPECT_EQ(a.blobs[i].angle_rad, b.blobs[i].angle_rad);
    EXPECT_EQ(a.blobs[i].bbox, b.blobs[i].bbox);
  }
  ASSERT_EQ(a.quads.size(), b.quads.size());
  for (size_t i = 0; i < a.quads.size(); ++i)
    for (int k = 0; k < 4; ++k) EXPECT_EQ(a.quads[i].corners[k], b.quads[i].corners[k]);
}

TEST(WindowedDetection, SameFeaturesAsTheWholeFrame) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  const Value doc = NearValve(1800);
  const sim::SimScenario scen = sim::ParseSimScenario(doc);
  struct Case {
    std::string detector, color;
    size_t min_blobs;
    bool quad;
  };
  const std::vector<Case> cases = {{"color_marks", "red", 1, false},
                                   {"color_marks", "green", 2, false},
                                   {"rect_vertices", "red", 1, true}};
  for (const Case& c : cases) {
    for (const std::string cam : {"head_left", "head_right"}) {
      SCOPED_TRACE(c.detector + "/" + c.color + " in " + cam);
      Value p = Value::Map();
      p.Set("color", c.color);
      auto det = Registry::Default().Create<FeatureDetector>(c.detector, p);
      const CameraModel* model = cam == "head_left" ? scen.robot.head_left.get() : scen.robot.head_right.get();
      auto full = MakeSim(doc);
      const Observation of = full->Observe();
      const Image& img = of.cameras.at(cam).image;
      const Features ff = det->Detect(img, model);
      ASSERT_GE(ff.blobs.size(), c.min_blobs) << ff.message;
      if (c.quad) ASSERT_FALSE(ff.quads.empty()) << ff.message;
      // The window Look() would ask for after this detection.
      ImageRect box;
      for (const auto& b : ff.blobs) box = box.Union(ImageRect{b.bbox[0], b.bbox[1], b.bbox[2], b.bbox[3]});
      const auto w = stages::TrackingWindow(box, Eigen::Vector2d::Zero(), img.width, img.height);
      ASSERT_TRUE(w.has_value());
      EXPECT_LT(w->area(), img.width * img.height / 4);  // a real saving
      auto win = MakeSim(doc);
      CameraHint h;
      h.window = *w;
      win->SetCameraHints({{cam, h}});
      const Observation ow = win->Observe();
      const Image& wimg = ow.cameras.at(cam).image;
      ASSERT_TRUE(wimg.windowed());
      ExpectSameFeatures(ff, det->Detect(wimg, model));
      // The detectors honour the valid region itself, not only the zeros: the
      // whole frame with a valid region set gives the same as well.
      Image marked = img;
      marked.valid = *w;
      ExpectSameFeatures(ff, det->Detect(marked, model));
      // A window that misses the marks finds none of them.
      Image away = img;
      away.valid = ImageRect{0, 0, 40, 40};
      EXPECT_TRUE(det->Detect(away, model).blobs.empty());
    }
  }
}

// stages::Look: requests a window around what it found; whole frame when lost;
// a detection cut by the window is not used and the next frame is whole.
TEST(Look, RequestsWindowsAndWholeFramesWhenLost) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  const Value doc = NearValve(2000);
  const RobotModel model = RobotModel::FromScenario(doc);
  StageContext ctx(&model, RegistryComponentMaker());
  ctx.SetCameraWindows(true);
  Value p = Value::Map();
  p.Set("color", "red");
  FeatureDetector& det = ctx.Detector("color_marks", p);
  auto sim = MakeSim(doc);
  Observation obs = sim->Observe();
  const Image whole = obs.cameras.at("head_left").image;
  stages::Sighting s;
  ctx.BeginCycle(FrameTree(), 0, 0.01);
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  ASSERT_TRUE(s.updated);
  ASSERT_TRUE(s.blob.has_value());
  ASSERT_TRUE(s.next_window.has_value());
  const Eigen::Vector4i bb = s.blob->bbox;
  EXPECT_TRUE(s.next_window->Contains(ImageRect{bb[0], bb[1], bb[2], bb[3]}.Grow(stages::kWindowMinMarginPx)));
  ASSERT_EQ(ctx.camera_requests().count("head_left"), 1u);
  EXPECT_EQ(ctx.camera_requests().at("head_left").window, s.next_window);
  EXPECT_TRUE(ctx.camera_requests().at("head_left").target_seen);
  const Blob first = *s.blob;

  // A frame that cuts the mark (window edge through it): not a measurement.
  Image cut = whole.Clone();
  cut.valid = ImageRect{bb[0] + bb[2] / 2, 0, whole.width - bb[0] - bb[2] / 2, whole.height};
  obs.cameras.at("head_left").image = cut;
  obs.cameras.at("head_left").stamp_s = 0.04;
  ctx.BeginCycle(FrameTree(), 0.04, 0.01);
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  EXPECT_FALSE(s.updated);
  EXPECT_TRUE(s.clipped);
  ASSERT_TRUE(s.blob.has_value());
  EXPECT_EQ(s.blob->centroid, first.centroid);  // the previous sighting is kept
  EXPECT_FALSE(s.next_window.has_value());
  EXPECT_FALSE(ctx.camera_requests().at("head_left").window.has_value());

  // The whole frame again: found, window again.
  obs.cameras.at("head_left").image = whole;
  obs.cameras.at("head_left").stamp_s = 0.08;
  ctx.BeginCycle(FrameTree(), 0.08, 0.01);
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  ASSERT_TRUE(s.updated && s.blob.has_value());
  EXPECT_TRUE(s.next_window.has_value());

  // Target lost (an empty frame): the next frame is whole, and "not seen".
  obs.cameras.at("head_left").image = Image(whole.width, whole.height, 3);
  obs.cameras.at("head_left").stamp_s = 0.12;
  ctx.BeginCycle(FrameTree(), 0.12, 0.01);
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  EXPECT_TRUE(s.updated);
  EXPECT_FALSE(s.blob.has_value());
  EXPECT_FALSE(s.next_window.has_value());
  EXPECT_FALSE(ctx.camera_requests().at("head_left").window.has_value());
  EXPECT_FALSE(ctx.camera_requests().at("head_left").target_seen);

  // No fresh frame this cycle: still requested (the stage reads the camera).
  obs.cameras.at("head_left").fresh = false;
  ctx.BeginCycle(FrameTree(), 0.13, 0.01);
  EXPECT_TRUE(ctx.camera_requests().empty());
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  EXPECT_EQ(ctx.camera_requests().count("head_left"), 1u);

  // Windows off: Look still reports the camera, never with a window.
  ctx.SetCameraWindows(false);
  obs.cameras.at("head_left").image = whole;
  obs.cameras.at("head_left").fresh = true;
  obs.cameras.at("head_left").stamp_s = 0.16;
  ctx.BeginCycle(FrameTree(), 0.16, 0.01);
  stages::Look(ctx, obs, "head_left", det, 30, &s);
  EXPECT_TRUE(s.next_window.has_value());
  EXPECT_FALSE(ctx.camera_requests().at("head_left").window.has_value());
}

TEST(TrackingWindow, MarginMotionAndWholeFrameWhenLarge) {
  const ImageRect box{100, 100, 40, 40};
  const auto w = stages::TrackingWindow(box, Eigen::Vector2d::Zero(), 640, 480);
  ASSERT_TRUE(w.has_value());
  EXPECT_EQ(*w, box.Grow(stages::kWindowMinMarginPx));
  // Motion grows it: 10 px/frame in u and v → 1.5 · 20 px more margin.
  const auto m = stages::TrackingWindow(box, Eigen::Vector2d(10, 10), 640, 480);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(*m, box.Grow(stages::kWindowMinMarginPx + 30));
  // Near the border: clipped to the image.
  EXPECT_EQ(stages::TrackingWindow(ImageRect{0, 0, 20, 20}, Eigen::Vector2d::Zero(), 640, 480)->x, 0);
  // Most of the image: whole frame.
  EXPECT_FALSE(stages::TrackingWindow(ImageRect{50, 50, 500, 380}, Eigen::Vector2d::Zero(), 640, 480).has_value());
  EXPECT_FALSE(stages::TrackingWindow(ImageRect{}, Eigen::Vector2d::Zero(), 640, 480).has_value());
}

// ------------------------------------------------------------------ engine

class HintBackend : public testing::FakeBackend {
 public:
  void Reset(uint64_t seed) override {
    FakeBackend::Reset(seed);
    for (const char* c : {"head_left", "head_right", "wrist_left"}) state().cameras[c] = CameraFrame();
  }
  void SetCameraHints(const std::map<std::string, CameraHint>& hints) override { sent.push_back(hints); }
  std::vector<std::map<std::string, CameraHint>> sent;
};

// Requests head_left with a window, wrist_left whole and "not seen".
class RequestingStage : public StageController {
 public:
  explicit RequestingStage(const Value& p) : p_(p) {}
  void Enter(StageContext&) override {}
  StageOutput Step(StageContext& ctx, const Observation&) override {
    ctx.RequestCamera("head_left", ImageRect{10, 20, 30, 40}, true);
    ctx.RequestCamera("head_left", ImageRect{50, 20, 10, 10}, true);  // merged: union
    ctx.RequestCamera("wrist_left", std::nullopt, false);
    StageOutput out;
    if (ctx.time_in_stage_s() >= p_.GetDouble("duration_s", 0.1)) out.status = {StageState::kDone, 0, "done"};
    return out;
  }

 private:
  Value p_;
};

std::unique_ptr<Engine> MakeEngine(HintBackend** backend, bool windows) {
  Engine::Setup s;
  auto b = std::make_unique<HintBackend>();
  *backend = b.get();
  s.backend = std::move(b);
  s.model = testing::FakeModel();
  s.stages = ParseStageSpecs(ParseYaml(R"(
- {name: one, controller: req, params: {duration_s: 0.1}, unseen_camera_rate_hz: {wrist_left: 5}}
- {name: two, controller: req, params: {duration_s: 0.1}}
)"));
  s.camera_windows = windows;
  s.make_controller = [](const StageSpec& spec) { return std::make_unique<RequestingStage>(spec.params); };
  return std::make_unique<Engine>(std::move(s));
}

TEST(EngineWindows, ForwardsRequestsAsHintsAndClearsThemOnStageChange) {
  HintBackend* backend = nullptr;
  auto engine = MakeEngine(&backend, true);
  ASSERT_TRUE(engine->Cycle());
  ASSERT_EQ(backend->sent.size(), 1u);  // the requests (nothing to clear on entering stage one)
  const auto h = backend->sent[0];
  ASSERT_EQ(h.size(), 3u);
  EXPECT_TRUE(h.at("head_left").wanted);
  EXPECT_EQ(h.at("head_left").window, (ImageRect{10, 20, 50, 40}));
  EXPECT_EQ(h.at("head_left").min_period_s, 0);
  EXPECT_FALSE(h.at("wrist_left").window.has_value());
  EXPECT_DOUBLE_EQ(h.at("wrist_left").min_period_s, 0.2);  // 5 Hz while nothing is seen
  EXPECT_FALSE(h.at("head_right").wanted);                  // nobody looked at it
  // Unchanged requests are not re-sent.
  ASSERT_TRUE(engine->Cycle());
  EXPECT_EQ(backend->sent.size(), 1u);
  // Stage two: hints cleared when it starts; it has no unseen rate for wrist_left.
  while (engine->Cycle() && engine->scheduler().current().name == "one") {
  }
  ASSERT_EQ(engine->scheduler().current().name, "two");
  bool cleared = false;
  for (const auto& m : backend->sent) cleared = cleared || m.empty();
  EXPECT_TRUE(cleared);
  engine->Cycle();
  EXPECT_EQ(backend->sent.back().at("wrist_left").min_period_s, 0);
}

TEST(EngineWindows, OffSendsNoHints) {
  HintBackend* backend = nullptr;
  auto engine = MakeEngine(&backend, false);
  for (int k = 0; k < 30 && engine->Cycle(); ++k) {
  }
  EXPECT_TRUE(backend->sent.empty());
}

TEST(EngineWindows, ScenarioKeyAndItsErrors) {
  if (!LoadPlugins()) GTEST_SKIP() << "plugins not built";
  Value doc = LoadDocument("valve", "scenarios");
  EXPECT_TRUE(Engine::Setup::FromScenario(doc).camera_windows);  // default on
  doc.Set("perception", ParseYaml("{camera_windows: false}"));
  EXPECT_FALSE(Engine::Setup::FromScenario(doc).camera_windows);
  doc.Set("perception", ParseYaml("{camera_window: false}"));
  try {
    Engine::Setup::FromScenario(doc);
    FAIL() << "unknown key accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown perception key 'camera_window'"), std::string::npos) << e.what();
  }
  doc.Set("perception", ParseYaml("[camera_windows]"));
  try {
    Engine::Setup::FromScenario(doc);
    FAIL() << "a list accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("perception: expected a map"), std::string::npos) << e.what();
  }
  try {
    ParseStageSpecs(ParseYaml("[{name: a, unseen_camera_rate_hz: [10]}]"));
    FAIL() << "a list accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unseen_camera_rate_hz: expected a map"), std::string::npos) << e.what();
  }
  try {
    ParseStageSpecs(ParseYaml("[{name: a, unseen_camera_rate_hz: {wrist_left: 0}}]"));
    FAIL() << "zero rate accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unseen_camera_rate_hz.wrist_left must be > 0"), std::string::npos) << e.what();
  }
}

// The whole pipeline on the simulator, windows on vs off: search and part of
// the approach give the same telemetry cycle by cycle (features without the
// window report, errors, commands) — windows and on-demand frames change what
// is rendered, not what the stages see.
struct TelemetryLog : EventSubscriber {
  void OnEvent(const Event& e) override {
    if (e.type != EventType::kTelemetry || !e.telemetry) return;
    FeatureReport report = e.telemetry->features;
    for (auto& [cam, c] : report) c.window.reset();
    const Value f = FeaturesToValue(report);
    const Command& c = e.telemetry->command;
    lines.push_back(e.telemetry->stage + " " + ToJson(f) + " " + ToJson(e.telemetry->errors) + " " +
                    std::to_string(c.base_velocity.x()) + " " + std::to_string(c.base_velocity.z()) + " " +
                    std::to_string(c.neck_q_dot.x()) + " " + std::to_string(c.neck_q_dot.y()));
  }
  std::vector<std::string> lines;
};

TEST(EngineWindows, SameTelemetryWithAndWithoutWindowsOnTheSimulator) {
  if (!LoadPlugins() || !Registry::Default().Find("stage_controller", "search")) GTEST_SKIP() << "plugins not built";
  auto run = [](bool windows, int cycles, int* windowed) {
    Value doc = LoadDocument("valve", "scenarios");
    // Reduced rates for unseen cameras act only with windows on (fewer frames by
    // design); this test compares windowing alone, so the rates are taken out.
    Value task = doc.At("task"), stages = Value::List();
    for (Value stage : task.At("stages").items()) {
      stage.Erase("unseen_camera_rate_hz");
      stages.Append(stage);
    }
    task.Set("stages", stages);
    doc.Set("task", task);
    Engine::Setup setup = Engine::Setup::FromScenario(doc, 1);
    setup.camera_windows = windows;
    Engine engine(std::move(setup));
    auto log = std::make_shared<TelemetryLog>();
    engine.bus().Subscribe(log);
    for (int k = 0; k < cycles && engine.Cycle(); ++k)
      for (const auto& [name, frame] : engine.last_observation().cameras) *windowed += frame.fresh && frame.image.windowed();
    return log->lines;
  };
  int windowed_on = 0, windowed_off = 0;
  const auto on = run(true, 300, &windowed_on);  // 3 s: search (2.08 s) and the start of approach
  const auto off = run(false, 300, &windowed_off);
  ASSERT_EQ(on.size(), off.size());
  int in_approach = 0;
  for (size_t k = 0; k < on.size(); ++k) {
    ASSERT_EQ(on[k], off[k]) << "cycle " << k;
    in_approach += on[k].rfind("approach ", 0) == 0;
  }
  EXPECT_GT(in_approach, 50);     // the comparison covers tracking, not only the search
  EXPECT_GT(windowed_on, 40);     // and windows were really used
  EXPECT_EQ(windowed_off, 0);
}

}  // namespace
}  // namespace vgrasp
