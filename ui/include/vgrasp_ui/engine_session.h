// EngineSession — runs one vgrasp::Engine for the console: a worker thread lives
// in the engine's own run loop (Engine::Serve), so Start/Pause/Step/Abort/Reset
// are the engine's commands and state() is the engine's state. Pacing to wall
// time is a PacedClock the loop advances (SetSpeed). The UI never blocks:
//  - the latest Snapshot (a RunSnapshot made by core's MakeRunSnapshot, plus the
//    camera images) is kept in one slot that each cycle overwrites — images are
//    converted at most every `image_period_ms` of wall time, so nothing queues;
//  - discrete events (stage entered/left, log, finished) go to a bounded queue.
// The UI polls both with TakeSnapshot()/TakeEvents() from a timer. Every event
// comes from the engine's thread.
#pragma once

#include <QImage>

#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vgrasp/engine/engine.h"
#include "vgrasp/engine/run_snapshot.h"

namespace vgrasp::ui {

struct Snapshot : RunSnapshot {
  std::map<std::string, QImage> images;  // latest converted frame per camera
  bool images_fresh = false;             // images changed since last take
};

struct SessionEvent {
  EventType type = EventType::kLog;
  double time_s = 0;
  std::string stage, outcome, message;
};

class EngineSession {
 public:
  // Loads plugins (default search paths) and creates the engine from `scenario`
  // (file or embedded name). Throws vgrasp::Error on bad scenarios.
  explicit EngineSession(const std::string& scenario, uint64_t seed = 1);
  ~EngineSession();

  const std::string& scenario_name() const { return scenario_name_; }
  const std::vector<StageSpec>& stages() const { return stages_; }
  const Value& task() const { return task_; }

  void Start() { engine_->Start(); }
  void Pause() { engine_->Pause(); }
  void Step() { engine_->Step(); }  // pauses, then one cycle
  void Abort(const std::string& reason = "operator abort (console)") { engine_->Abort(reason); }
  void Reset() { engine_->Reset(seed_); }
  // 1 = real time, N = N times faster, <= 0 = as fast as possible.
  void SetSpeed(double factor) { pacing_->SetSpeedFactor(factor); }

  EngineState state() const { return engine_->state(); }
  bool paused() const { return state() == EngineState::kPaused; }
  // Latest command applied (copied on the engine's thread; for tests).
  Command last_command() const;

  std::optional<Snapshot> TakeSnapshot();
  std::vector<SessionEvent> TakeEvents();

  static constexpr size_t kMaxQueuedEvents = 2000;
  int image_period_ms = 50;

 private:
  class Subscriber;

  std::string scenario_name_;
  uint64_t seed_;
  std::shared_ptr<PacedClock> pacing_;
  std::unique_ptr<Engine> engine_;
  std::vector<StageSpec> stages_;
  Value task_ = Value::Map();
  std::shared_ptr<Subscriber> subscriber_;
  std::thread worker_;

  mutable std::mutex data_mutex_;
  std::optional<Snapshot> latest_;
  std::deque<SessionEvent> events_;
  Command last_command_;
};

}  // namespace vgrasp::ui
