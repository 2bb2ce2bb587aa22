// vgrasp::Error — the one exception type for bad configuration or input.
//
// An Error carries every problem found (not just the first), each with where it
// came from: file, line, key and sample index when known. It maps to one of the
// process exit codes documented in docs/cli.md. Expected run-time outcomes
// (mark not found, solver did not converge) are status values, not Errors.
//
//   throw vgrasp::Error(ExitCode::kBadInput, "rotation is not orthonormal",
//                       {.file = "rig.yaml", .line = 4, .key = "T_right_left"});
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace vgrasp {

// Process exit codes, shared by every subcommand (docs/cli.md).
enum class ExitCode : int {
  kSuccess = 0,
  kTaskFailed = 1,       // the task ran but did not succeed
  kUsage = 2,            // bad command line
  kConfig = 3,           // bad configuration/scenario/parameter file
  kBadInput = 4,         // bad data file or image
  kNotFound = 5,         // the thing to measure was not found (e.g. no mark)
  kPlugin = 6,           // plugin loading/creation failed
  kAborted = 7,          // operator or safety abort
  kDegenerate = 8,       // data too poor to give an answer (rank deficient)
  kOutputExists = 9,     // refusing to overwrite without --force
  kInternal = 70,        // a bug: please report
};

// Where a problem was found. Empty/negative members are unknown.
struct ErrorContext {
  std::string file;
  int line = -1;         // 1-based
  int column = -1;       // 1-based
  std::string key;       // e.g. "left.kx" or "samples[3].T_base_head"
  int sample = -1;       // 0-based sample/image index
};

struct Problem {
  std::string message;
  ErrorContext where;
  std::string ToString() const;  // "file:line: key: message (sample 3)"
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string message, ErrorContext where = {});
  Error(ExitCode code, std::vector<Problem> problems);

  ExitCode code() const { return code_; }
  int exit_code() const { return static_cast<int>(code_); }
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  static std::string Join(const std::vector<Problem>& problems);
  ExitCode code_;
  std::vector<Problem> problems_;
};

// Collects problems and throws them together, so a user sees every mistake in a
// file at once rather than one per run.
class ProblemList {
 public:
  void Add(std::string message, ErrorContext where = {});
  bool empty() const { return problems_.empty(); }
  void ThrowIfAny(ExitCode code) const;
  const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

std::string ExitCodeName(ExitCode code);

}  // namespace vgrasp

// Broken programmer preconditions (not user errors): abort with a message.
#define VGRASP_CHECK(cond)                                                  \
  do {                                                                      \
    if (!(cond)) ::vgrasp::internal::CheckFailed(#cond, __FILE__, __LINE__); \
  } while (0)

namespace vgrasp::internal {
[[noreturn]] void CheckFailed(const char* cond, const char* file, int line);
}
