// Helpers shared by tests: run the CLI and capture its output, temp folders,
// shared-data lookup (skip with a message when ../shared/data is absent), the
// build's plugins in the default registry.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <initializer_list>
#include <utility>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "vgrasp/plugin/registry.h"

namespace vgrasp::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};

// Runs `vgrasp <args>` (args are passed to /bin/sh; quote as needed).
inline CliResult RunCli(const std::string& args) {
  namespace fs = std::filesystem;
  static int counter = 0;
  const fs::path err_file = fs::temp_directory_path() /
                            ("vgrasp_test_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  const std::string cmd = std::string(VGRASP_CLI) + " " + args + " 2>" + err_file.string();
  CliResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  FILE* ef = fopen(err_file.c_str(), "r");
  if (ef) {
    while ((n = fread(buf.data(), 1, buf.size(), ef)) > 0) r.err.append(buf.data(), n);
    fclose(ef);
  }
  fs::remove(err_file);
  return r;
}

// A fresh empty folder under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("vgrasp_test_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Path into ../shared/data, or "" when the folder is absent (caller should GTEST_SKIP).
inline std::string SharedData(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(VGRASP_SHARED_DATA_DIR) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

#define VGRASP_REQUIRE_SHARED_DATA(var, relative)                                            \
  const std::string var = ::vgrasp::testing::SharedData(relative);                          \
  if (var.empty()) GTEST_SKIP() << "shared data not present: " << VGRASP_SHARED_DATA_DIR << "/" \
                                << relative << " (tests on public real data are skipped)"

// Loads the build's plugins into Registry::Default() (once per process); true
// when loading raised no problem and every (kind, name) in `required` is
// registered — callers GTEST_SKIP otherwise.
inline bool LoadBuildPlugins(std::initializer_list<std::pair<const char*, const char*>> required) {
  static const bool loaded = [] {
    try {
      Registry::Default().AddSearchPath(VGRASP_PLUGIN_DIR);
      Registry::Default().Load();
      return true;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "plugins not loaded: %s\n", e.what());
      return false;
    }
  }();
  if (!loaded) return false;
  for (const auto& [kind, name] : required)
    if (!Registry::Default().Find(kind, name)) return false;
  return true;
}

}  // namespace vgrasp::testing
