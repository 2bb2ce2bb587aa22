// vgrasp::Recorder — an EventBus subscriber that writes a session to a folder:
// `events.jsonl` (one JSON object per line: every event, telemetry included) and
// camera frames as PPM/PGM images at a reduced rate under `frames/`
// (`<camera>_<cycle>.ppm`), listed in the telemetry line of that cycle. Format:
// docs/formats.md, "Recording". ReadRecording() loads it back for replay.
#pragma once

#include <fstream>
#include <string>
#include <vector>

#include "vgrasp/engine/event_bus.h"
#include "vgrasp/io/value.h"

namespace vgrasp {

struct RecorderOptions {
  double frame_period_s = 0.5;   // at most one frame per camera per period; <= 0: none
  int telemetry_every = 1;       // write every n-th telemetry event
};

class Recorder : public EventSubscriber {
 public:
  // Creates `dir` (and dir/frames). Throws Error(kOutputExists) if dir/events.jsonl
  // exists and !overwrite, Error(kBadInput) if it cannot be created.
  Recorder(const std::string& dir, RecorderOptions options = {}, bool overwrite = false,
           const Value& header = Value::Map());
  void OnEvent(const Event& event) override;
  void Flush();

 private:
  std::string dir_;
  RecorderOptions options_;
  std::ofstream out_;
  double last_frame_s_ = -1e300;
  int64_t telemetry_count_ = 0;
};

// All lines of dir/events.jsonl. Throws Error(kBadInput) naming the line on bad JSON.
std::vector<Value> ReadRecording(const std::string& dir);

// Writes an 8-bit image as binary PPM (3 channels, converted from BGR) or PGM.
void WritePnm(const std::string& path, const Image& image);

}  // namespace vgrasp
