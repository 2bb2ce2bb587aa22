#include "vgrasp/engine/event_bus.h"

#include <algorithm>
#include <iostream>

namespace vgrasp {

EventSubscriber::~EventSubscriber() = default;

void EventBus::Subscribe(std::shared_ptr<EventSubscriber> subscriber) {
  std::lock_guard<std::mutex> lock(mutex_);
  subscribers_.push_back(std::move(subscriber));
}

void EventBus::Unsubscribe(const EventSubscriber* subscriber) {
  std::lock_guard<std::mutex> lock(mutex_);
  subscribers_.erase(std::remove_if(subscribers_.begin(), subscribers_.end(),
                                    [&](const auto& s) { return s.get() == subscriber; }),
                     subscribers_.end());
}

size_t EventBus::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return subscribers_.size();
}

void EventBus::Publish(const Event& event) {
  std::vector<std::shared_ptr<EventSubscriber>> subs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    subs = subscribers_;
  }
  for (const auto& s : subs) {
    try {
      s->OnEvent(event);
    } catch (const std::exception& e) {
      // A broken subscriber must not stop the control loop.
      std::cerr << "vgrasp: event subscriber failed and was removed: " << e.what() << "\n";
      Unsubscribe(s.get());
    } catch (...) {
      std::cerr << "vgrasp: event subscriber failed (a non-standard exception) and was removed\n";
      Unsubscribe(s.get());
    }
  }
}

}  // namespace vgrasp
