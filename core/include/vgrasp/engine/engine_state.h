// The engine's run state (what Engine::state() says and kStateChanged events carry).
#pragma once

namespace vgrasp {

enum class EngineState { kIdle, kRunning, kPaused, kSucceeded, kFailed, kAborted };
const char* EngineStateName(EngineState s);
inline bool IsOver(EngineState s) {
  return s == EngineState::kSucceeded || s == EngineState::kFailed || s == EngineState::kAborted;
}

}  // namespace vgrasp
