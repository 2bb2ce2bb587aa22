#include "vgrasp/engine/recorder.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "vgrasp/io/yaml.h"

namespace vgrasp {

namespace fs = std::filesystem;

void WritePnm(const std::string& path, const Image& image) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(ExitCode::kBadInput, "cannot write image", {path});
  const bool colour = image.channels == 3;
  f << (colour ? "P6\n" : "P5\n") << image.width << " " << image.height << "\n255\n";
  if (!colour) {
    f.write(reinterpret_cast<const char*>(image.data()), static_cast<std::streamsize>(image.width) * image.height);
    return;
  }
  std::vector<uint8_t> row(static_cast<size_t>(image.width) * 3);
  for (int v = 0; v < image.height; ++v) {
    const uint8_t* src = image.row(v);
    for (int u = 0; u < image.width; ++u) {  // BGR → RGB
      row[3 * u] = src[3 * u + 2];
      row[3 * u + 1] = src[3 * u + 1];
      row[3 * u + 2] = src[3 * u];
    }
    f.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size()));
  }
}

Recorder::Recorder(const std::string& dir, RecorderOptions options, bool overwrite, const Value& header)
    : dir_(dir), options_(options) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "frames", ec);
  if (ec) throw Error(ExitCode::kBadInput, "cannot create recording folder: " + ec.message(), {dir});
  const fs::path events = fs::path(dir) / "events.jsonl";
  if (fs::exists(events) && !overwrite)
    throw Error(ExitCode::kOutputExists, "recording exists (use --force to overwrite)", {events.string()});
  out_.open(events, std::ios::trunc);
  if (!out_) throw Error(ExitCode::kBadInput, "cannot write recording", {events.string()});
  Value h = Value::Map();
  h.Set("type", "header");
  h.Set("format", "vgrasp-recording");
  h.Set("version", 1);
  h.Set("units", "mm");
  for (const auto& [k, v] : header.entries()) h.Set(k, v);
  out_ << ToJson(h) << "\n";
}

void Recorder::OnEvent(const Event& event) {
  Value line = Value::Map();
  line.Set("type", EventTypeName(event.type));
  line.Set("time_s", event.time_s);
  if (!event.stage.empty()) line.Set("stage", event.stage);
  if (!event.outcome.empty()) line.Set("outcome", event.outcome);
  if (!event.message.empty()) line.Set("message", event.message);
  if (event.type == EventType::kTelemetry && event.telemetry) {
    const bool frame_due = options_.frame_period_s > 0 && event.time_s - last_frame_s_ >= options_.frame_period_s;
    if (!frame_due && (telemetry_count_++ % std::max(1, options_.telemetry_every)) != 0) return;
    line.Set("telemetry", TelemetryToValue(*event.telemetry));
    if (frame_due && event.observation) {
      Value frames = Value::Map();
      for (const auto& [name, cam] : event.observation->cameras) {
        if (cam.image.empty()) continue;
        const std::string file =
            "frames/" + name + "_" + std::to_string(event.telemetry->cycle) + (cam.image.channels == 3 ? ".ppm" : ".pgm");
        WritePnm((fs::path(dir_) / file).string(), cam.image);
        frames.Set(name, file);
      }
      if (frames.size()) {
        line.Set("frames", frames);
        last_frame_s_ = event.time_s;
      }
    }
  }
  out_ << ToJson(line) << "\n";
  if (event.type == EventType::kFinished) out_.flush();
}

void Recorder::Flush() { out_.flush(); }

std::vector<Value> ReadRecording(const std::string& dir) {
  const fs::path events = fs::path(dir) / "events.jsonl";
  std::ifstream f(events);
  if (!f) throw Error(ExitCode::kBadInput, "not a recording folder (no events.jsonl)", {dir});
  std::vector<Value> lines;
  std::string line;
  int n = 0;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    try {
      lines.push_back(ParseJson(line, events.string()));
    } catch (const Error& e) {
      throw Error(ExitCode::kBadInput, std::string("bad JSON line: ") + e.what(), {events.string(), n});
    }
  }
  if (lines.empty() || lines[0].GetString("format", "") != "vgrasp-recording")
    throw Error(ExitCode::kBadInput, "not a vgrasp recording (first line must be the header)", {events.string(), 1});
  return lines;
}

}  // namespace vgrasp
