#include "vgrasp_ui/engine_session.h"

#include <chrono>

#include "vgrasp/camera/camera_model.h"
#include "vgrasp/io/resources.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp_ui/camera_view.h"

namespace vgrasp::ui {

using Clock = std::chrono::steady_clock;

// Runs on the engine thread: copy what the UI needs, convert images at a bounded
// rate, never block on the UI.
class EngineSession::Subscriber : public EventSubscriber {
 public:
  explicit Subscriber(EngineSession* s) : s_(s) {}
  void OnEvent(const Event& e) override {
    if (e.type == EventType::kTelemetry && e.telemetry) {
      OnTelemetry(*e.telemetry, e.observation);
      return;
    }
    if (e.type == EventType::kStageEntered || e.type == EventType::kStageLeft) force_images_ = true;
    std::lock_guard<std::mutex> lock(s_->data_mutex_);
    s_->events_.push_back({e.type, e.time_s, e.stage, e.outcome, e.message});
    while (s_->events_.size() > kMaxQueuedEvents) s_->events_.pop_front();
  }

 private:
  void OnTelemetry(const Telemetry& t, const Observation* obs) {
    Snapshot snap;
    snap.cycle = t.cycle;
    snap.time_s = t.time_s;
    snap.stage = t.stage;
    snap.time_in_stage_s = t.time_in_stage_s;
    snap.error_norm = t.error_norm;
    snap.T_base = t.frames.frames();
    snap.features = t.features;
    snap.errors = t.errors;
    snap.command = t.command;
    snap.safety_flags = t.safety_flags;
    // Reproject the believed mark into the head cameras (the operator sees at a
    // glance whether the estimate sits on the red square).
    if (const auto& size = s_->engine_->target().mark_size_mm; size && t.frames.Has("valve")) {
      const double hx = 0.5 * size->x(), hy = 0.5 * size->y();
      for (const char* cam : {"head_left", "head_right"}) {
        const CameraModel* model = s_->engine_->model().camera(cam);
        if (!model || !t.frames.Has(cam)) continue;
        const Transform T_cam_valve = t.frames.Get(cam, "valve");
        std::vector<Eigen::Vector2d> px;
        for (auto [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
          if (auto p = model->Project(T_cam_valve * Eigen::Vector3d(sx * hx, sy * hy, 0))) px.push_back(*p);
        if (px.size() == 4) snap.reprojected_mark[cam] = px;
      }
    }
    if (auto truth = s_->engine_->backend().Truth()) {
      snap.T_world_true = truth->T_world;
      snap.truth_scalars = truth->scalars;
    }
    const auto now = Clock::now();
    const bool due = now - last_images_ > std::chrono::milliseconds(s_->image_period_ms);
    if (obs && (due || force_images_)) {
      for (const auto& [name, frame] : obs->cameras) {
        if (frame.image.empty()) continue;
        images_[name] = ImageConverter::ToQImage(frame.image.width, frame.image.height,
                                                 frame.image.channels, frame.image.data());
      }
      last_images_ = now;
      force_images_ = false;
      images_fresh_ = true;
    }
    snap.images = images_;  // QImage is implicitly shared: cheap
    std::lock_guard<std::mutex> lock(s_->data_mutex_);
    snap.images_fresh = images_fresh_ || (s_->latest_ && s_->latest_->images_fresh);
    images_fresh_ = false;
    s_->latest_ = std::move(snap);
    s_->last_command_ = t.command;
  }

  EngineSession* s_;
  std::map<std::string, QImage> images_;
  Clock::time_point last_images_{};
  bool force_images_ = true;
  bool images_fresh_ = false;
};

EngineSession::EngineSession(const std::string& scenario, uint64_t seed)
    : scenario_name_(scenario), seed_(seed) {
  Registry& reg = Registry::Default();
  reg.AddDefaultSearchPaths();
  reg.Load();
  const Value doc = LoadDocument(scenario, "scenarios");
  scenario_name_ = doc.where().file;
  Engine::Setup setup = Engine::Setup::FromScenario(doc, seed);
  // The console shows every camera whole: no tracking windows / on-demand frames
  // (perception.camera_windows is for headless runs).
  setup.camera_windows = false;
  stages_ = setup.stages;
  task_ = setup.task;
  engine_ = std::make_unique<Engine>(std::move(setup));
  last_command_ = Command::Zero(engine_->model().arms[0].dof());
  subscriber_ = std::make_shared<Subscriber>(this);
  engine_->bus().Subscribe(subscriber_);
  worker_ = std::thread([this] { WorkerLoop(); });
}

EngineSession::~EngineSession() {
  quit_ = true;
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void EngineSession::Start() {
  running_ = true;
  wake_.notify_all();
}
void EngineSession::Pause() { running_ = false; }
void EngineSession::Step() {
  running_ = false;
  ++steps_;
  wake_.notify_all();
}
void EngineSession::Abort(const std::string& reason) {
  engine_->Abort(reason);
  abort_pending_ = true;
  wake_.notify_all();
}
void EngineSession::Reset() {
  running_ = false;
  reset_pending_ = true;
  wake_.notify_all();
}
void EngineSession::SetSpeed(double factor) { speed_ = factor; }

EngineState EngineSession::state() const { return engine_->state(); }

Command EngineSession::last_command() const {
  std::lock_guard<std::mutex> lock(const_cast<std::mutex&>(data_mutex_));
  return last_command_;
}

std::optional<Snapshot> EngineSession::TakeSnapshot() {
  std::lock_guard<std::mutex> lock(data_mutex_);
  std::optional<Snapshot> out = std::move(latest_);
  latest_.reset();
  return out;
}

std::vector<SessionEvent> EngineSession::TakeEvents() {
  std::lock_guard<std::mutex> lock(data_mutex_);
  std::vector<SessionEvent> out(events_.begin(), events_.end());
  events_.clear();
  return out;
}

void EngineSession::WorkerLoop() {
  auto anchor_wall = Clock::now();
  double anchor_sim = 0;
  double last_speed = speed_.load();
  while (!quit_) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(100), [&] {
        return quit_ || reset_pending_ || abort_pending_ || steps_ > 0 || (running_ && !finished_);
      });
    }
    if (quit_) break;
    if (reset_pending_.exchange(false)) {
      engine_->Reset(seed_);
      finished_ = false;
      abort_pending_ = false;
      steps_ = 0;
      continue;
    }
    const bool abort_now = abort_pending_.exchange(false);
    const bool step = steps_ > 0;
    if (!abort_now && !step && !(running_ && !finished_)) continue;
    if (step) --steps_;
    if (finished_ && !abort_now) continue;
    const bool more = engine_->Cycle();  // an abort is applied inside this cycle
    if (!more) {
      finished_ = true;
      running_ = false;
      continue;
    }
    // Pace simulated time to wall time by the speed factor.
    const double speed = speed_.load();
    const double sim = engine_->last_observation().time_s;
    if (speed != last_speed || !running_) {
      anchor_wall = Clock::now();
      anchor_sim = sim;
      last_speed = speed;
    }
    if (speed > 0 && running_) {
      const auto due = anchor_wall + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>((sim - anchor_sim) / speed));
      if (due > Clock::now()) std::this_thread::sleep_until(due);
      else if (Clock::now() - due > std::chrono::milliseconds(250)) {  // fell behind: re-anchor
        anchor_wall = Clock::now();
        anchor_sim = sim;
      }
    }
  }
}

}  // namespace vgrasp::ui
