#include "vgrasp/error.h"

#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace vgrasp {

std::string Problem::ToString() const {
  std::ostringstream out;
  if (!where.file.empty()) {
    out << where.file;
    if (where.line > 0) out << ":" << where.line;
    out << ": ";
  } else if (where.line > 0) {
    out << "line " << where.line << ": ";
  }
  if (!where.key.empty()) out << where.key << ": ";
  out << message;
  if (where.sample >= 0) out << " (sample " << where.sample << ")";
  return out.str();
}

Error::Error(ExitCode code, std::string message, ErrorContext where)
    : Error(code, std::vector<Problem>{Problem{std::move(message), std::move(where)}}) {}

Error::Error(ExitCode code, std::vector<Problem> problems)
    : std::runtime_error(Join(problems)), code_(code), problems_(std::move(problems)) {}

std::string Error::Join(const std::vector<Problem>& problems) {
  std::string text;
  for (size_t i = 0; i < problems.size(); ++i) {
    if (i) text += "\n";
    text += problems[i].ToString();
  }
  return text;
}

void ProblemList::Add(std::string message, ErrorContext where) {
  problems_.push_back({std::move(message), std::move(where)});
}

void ProblemList::ThrowIfAny(ExitCode code) const {
  if (!problems_.empty()) throw Error(code, problems_);
}

std::string ExitCodeName(ExitCode code) {
  switch (code) {
    case ExitCode::kSuccess: return "success";
    case ExitCode::kTaskFailed: return "task_failed";
    case ExitCode::kUsage: return "usage";
    case ExitCode::kConfig: return "config_error";
    case ExitCode::kBadInput: return "bad_input";
    case ExitCode::kNotFound: return "not_found";
    case ExitCode::kPlugin: return "plugin_error";
    case ExitCode::kAborted: return "aborted";
    case ExitCode::kDegenerate: return "degenerate";
    case ExitCode::kOutputExists: return "output_exists";
    case ExitCode::kInternal: return "internal_error";
  }
  return "unknown";
}

namespace internal {
void CheckFailed(const char* cond, const char* file, int line) {
  std::fprintf(stderr, "vgrasp: internal check failed: %s at %s:%d\n", cond, file, line);
  std::abort();
}
}  // namespace internal

}  // namespace vgrasp
