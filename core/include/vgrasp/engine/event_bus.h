// vgrasp::EventBus — the one way the engine tells the world what happens: stage
// transitions, per-cycle telemetry, logs. The console, the recorder and the CLI's
// summary are all subscribers. Subscribers are called synchronously on the
// engine's thread, in subscription order; a subscriber that needs another thread
// (a GUI) copies what it needs into its own queue. A subscriber that throws is
// unsubscribed and the problem logged: it must never stop the control loop.
//
//   struct Printer : EventSubscriber {
//     void OnEvent(const Event& e) override { if (e.type == EventType::kStageEntered) ...; }
//   };
//   engine.bus().Subscribe(std::make_shared<Printer>());
#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "vgrasp/engine/telemetry.h"

namespace vgrasp {

class EventSubscriber {
 public:
  virtual ~EventSubscriber();
  virtual void OnEvent(const Event& event) = 0;
};

class EventBus {
 public:
  void Subscribe(std::shared_ptr<EventSubscriber> subscriber);
  void Unsubscribe(const EventSubscriber* subscriber);
  void Publish(const Event& event);
  size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<EventSubscriber>> subscribers_;
};

}  // namespace vgrasp
