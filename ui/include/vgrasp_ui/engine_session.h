// EngineSession — runs one vgrasp::Engine on a worker thread for the console and
// hands the UI what it needs without ever blocking it:
//  - the latest Snapshot (believed frames, truth, features, errors, command,
//    camera images) is kept in one slot that each cycle overwrites — images are
//    converted at most every `image_period_ms` of wall time, so nothing queues;
//  - discrete events (stage entered/left, log, finished) go to a bounded queue.
// The UI polls both with TakeSnapshot()/TakeEvents() from a timer.
//
// Commands (any thread): Start, Pause, Step, Abort, Reset, SetSpeed. Abort wakes
// the worker even when paused, so it takes effect at the very next cycle.
#pragma once

#include <QImage>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vgrasp/engine/engine.h"

namespace vgrasp::ui {

struct Snapshot {
  int64_t cycle = 0;
  double time_s = 0;
  std::string stage;
  double time_in_stage_s = 0;
  double error_norm = 0;
  std::map<std::string, Transform> T_base;        // believed frames (pose in base)
  std::map<std::string, Transform> T_world_true;  // simulator truth (may be empty)
  std::map<std::string, double> truth_scalars;
  FeatureReport features;
  Value errors = Value::Map();
  Command command;
  uint32_t safety_flags = 0;
  std::map<std::string, QImage> images;           // latest converted frame per camera
  // The mark's model (task.target.mark_size_mm about the believed valve frame)
  // projected through each head camera's believed model: real pixels, 4 corners.
  std::map<std::string, std::vector<Eigen::Vector2d>> reprojected_mark;
  bool images_fresh = false;                      // images changed since last take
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

  void Start();
  void Pause();
  void Step();
  void Abort(const std::string& reason = "operator abort (console)");
  void Reset();
  // 1 = real time, N = N times faster, <= 0 = as fast as possible.
  void SetSpeed(double factor);

  EngineState state() const;
  bool paused() const { return !running_.load(); }
  // Latest command applied (copied under the engine's cycle; for tests).
  Command last_command() const;

  std::optional<Snapshot> TakeSnapshot();
  std::vector<SessionEvent> TakeEvents();

  static constexpr size_t kMaxQueuedEvents = 2000;
  int image_period_ms = 50;

 private:
  class Subscriber;
  void WorkerLoop();

  std::string scenario_name_;
  uint64_t seed_;
  std::unique_ptr<Engine> engine_;
  std::vector<StageSpec> stages_;
  Value task_ = Value::Map();
  std::shared_ptr<Subscriber> subscriber_;

  std::thread worker_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> quit_{false}, running_{false}, abort_pending_{false}, reset_pending_{false};
  std::atomic<int> steps_{0};
  std::atomic<double> speed_{1.0};
  std::atomic<bool> finished_{false};

  std::mutex data_mutex_;
  std::optional<Snapshot> latest_;
  std::deque<SessionEvent> events_;
  Command last_command_;
};

}  // namespace vgrasp::ui
