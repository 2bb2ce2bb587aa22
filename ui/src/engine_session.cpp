#include "vgrasp_ui/engine_session.h"

#include <chrono>

#include "vgrasp/io/resources.h"
#include "vgrasp/plugin/registry.h"
#include "vgrasp_ui/camera_view.h"

namespace vgrasp::ui {

using SteadyClock = std::chrono::steady_clock;

// Runs on the engine thread: the snapshot from core's pure function, images
// converted at a bounded rate, never blocking on the UI.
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
    const Engine& engine = *s_->engine_;
    Snapshot snap;
    static_cast<RunSnapshot&>(snap) =
        MakeRunSnapshot(engine.state(), t, s_->engine_->backend().Truth(), engine.model(), engine.target().mark_size_mm);
    const auto now = SteadyClock::now();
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
  SteadyClock::time_point last_images_{};
  bool force_images_ = true;
  bool images_fresh_ = false;
};

EngineSession::EngineSession(const std::string& scenario, uint64_t seed)
    : scenario_name_(scenario),
      seed_(seed),
      pacing_(std::make_shared<PacedClock>(std::make_unique<SimulatedClock>(), 1.0)) {
  Registry& reg = Registry::Default();
  reg.AddDefaultSearchPaths();
  reg.Load();
  const Value doc = LoadDocument(scenario, "scenarios");
  scenario_name_ = doc.where().file;
  Engine::Setup setup = Engine::Setup::FromScenario(doc, seed);
  // The console shows every camera whole: no tracking windows / on-demand frames
  // (perception.camera_windows is for headless runs).
  setup.camera_windows = false;
  setup.pacing = pacing_;
  stages_ = setup.stages;
  task_ = setup.task;
  engine_ = std::make_unique<Engine>(std::move(setup));
  last_command_ = Command::Zero(engine_->model().arms[0].dof());
  subscriber_ = std::make_shared<Subscriber>(this);
  engine_->bus().Subscribe(subscriber_);
  worker_ = std::thread([this] { engine_->Serve(); });
  // From here on commands (Reset too) are requests the loop carries out.
  while (!engine_->serving()) std::this_thread::yield();
}

EngineSession::~EngineSession() {
  engine_->Interrupt();
  if (worker_.joinable()) worker_.join();
}

Command EngineSession::last_command() const {
  std::lock_guard<std::mutex> lock(data_mutex_);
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

}  // namespace vgrasp::ui
