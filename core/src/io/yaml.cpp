// YAML/JSON <-> Value. yaml-cpp and nlohmann::json stay inside this file.
#include "vgrasp/io/yaml.h"

#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

// Thrown inside the number parser; turned into an Error with the node's place.
struct NumberOutOfRange {};

bool ParseNumber(const std::string& s, Value* out) {
  if (s.empty()) return false;
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(begin, &end, 10);
  if (*end == '\0' && errno == 0 && s.find_first_of(".eE") == std::string::npos) {
    *out = Value(static_cast<int64_t>(i));
    return true;
  }
  std::string lower = s;
  for (char& c : lower) c = static_cast<char>(std::tolower(c));
  if (lower == ".nan" || lower == "nan") return *out = Value(std::nan("")), true;
  if (lower == ".inf" || lower == "+.inf" || lower == "inf") return *out = Value(HUGE_VAL), true;
  if (lower == "-.inf" || lower == "-inf") return *out = Value(-HUGE_VAL), true;
  errno = 0;
  const double d = std::strtod(begin, &end);
  if (*end == '\0' && errno == 0) return *out = Value(d), true;
  // Overflow (1e400) is a number nobody meant, not a string; underflow reads as
  // the nearest double (0 or a denormal), as in every YAML reader.
  if (*end == '\0' && errno == ERANGE) {
    if (std::isinf(d)) throw NumberOutOfRange{};
    return *out = Value(d), true;
  }
  return false;
}

// Budgets that bound the work of reading any document, so a small hostile file
// cannot exhaust the stack (deep nesting) or memory (nested aliases: "billion
// laughs"). Real vgrasp documents are far below them (the largest, a recording
// line or a head-eye dataset, holds a few thousand nodes, nesting < 12).
struct ReadBudget {
  int depth = 0;
  int64_t nodes = 0;
  std::string file;
};

void Spend(ReadBudget& b, int line, int column, const std::string& key) {
  if (++b.nodes > kMaxDocumentNodes)
    throw Error(ExitCode::kBadInput,
                "document too large: more than " + std::to_string(kMaxDocumentNodes) +
                    " values (after expanding aliases)",
                {b.file, line, column, key});
  if (b.depth > kMaxDocumentDepth)
    throw Error(ExitCode::kBadInput,
                "document nested too deeply: more than " + std::to_string(kMaxDocumentDepth) +
                    " levels",
                {b.file, line, column, key});
}

Value FromYaml(const YAML::Node& node, const std::string& file, const std::string& key,
               ReadBudget& budget) {
  const YAML::Mark mark = node.Mark();
  const int line = mark.is_null() ? -1 : mark.line + 1, column = mark.is_null() ? -1 : mark.column + 1;
  Spend(budget, line, column, key);
  struct Nest {
    int& d;
    explicit Nest(int& depth) : d(depth) { ++d; }
    ~Nest() { --d; }
  } nest(budget.depth);
  Value v;
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      break;
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (node.Tag() == "!") {  // quoted: always a string
        v = Value(s);
      } else if (s == "true" || s == "True" || s == "TRUE") {
        v = Value(true);
      } else if (s == "false" || s == "False" || s == "FALSE") {
        v = Value(false);
      } else if (s == "~" || s == "null" || s == "Null" || s == "NULL") {
        v = Value();
      } else {
        bool number = false;
        try {
          number = ParseNumber(s, &v);
        } catch (const NumberOutOfRange&) {
          throw Error(ExitCode::kConfig, "number out of the range of a double: " + s,
                      {file, line, column, key});
        }
        if (!number) v = Value(s);
      }
      break;
    }
    case YAML::NodeType::Sequence: {
      v = Value::List();
      size_t i = 0;
      for (const auto& item : node) v.Append(FromYaml(item, file, key + "[" + std::to_string(i++) + "]", budget));
      break;
    }
    case YAML::NodeType::Map: {
      v = Value::Map();
      for (const auto& kv : node) {
        const std::string k = kv.first.as<std::string>();
        const std::string child_key = key.empty() ? k : key + "." + k;
        if (v.Has(k)) {
          throw Error(ExitCode::kConfig, "duplicate key",
                      {file, kv.first.Mark().line + 1, kv.first.Mark().column + 1, child_key});
        }
        v.Set(k, FromYaml(kv.second, file, child_key, budget));
      }
      break;
    }
  }
  v.SetWhere({file, line, column, key});
  return v;
}

std::string FormatDouble(double d) {
  if (std::isnan(d)) return ".nan";
  if (std::isinf(d)) return d > 0 ? ".inf" : "-.inf";
  // Shortest representation that reads back exactly.
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // stays a float on re-read
  return s;
}

bool LooksLikeNonString(const std::string& s) {
  Value tmp;
  bool number = false;
  try {
    number = ParseNumber(s, &tmp);
  } catch (const NumberOutOfRange&) {
    number = true;
  }
  return s.empty() || number || s == "true" || s == "false" || s == "~" ||
         s == "null" || s == "True" || s == "False" || s == "Null";
}

bool IsFlatNumberList(const Value& v) {
  if (!v.IsList()) return false;
  for (const Value& item : v.items())
    if (!item.IsNumber()) return false;
  return true;
}

void Emit(YAML::Emitter& out, const Value& v) {
  switch (v.type()) {
    case Value::Type::kNull: out << YAML::Null; break;
    case Value::Type::kBool: out << (v.AsBool() ? "true" : "false"); break;
    case Value::Type::kInt: out << std::to_string(v.AsInt()); break;
    case Value::Type::kDouble: out << FormatDouble(v.AsDoubleAllowNonFinite()); break;
    case Value::Type::kString:
      if (LooksLikeNonString(v.AsString())) out << YAML::DoubleQuoted;
      out << v.AsString();
      break;
    case Value::Type::kList: {
      // Numbers and matrices (lists of number rows) in flow style: one row per line.
      const bool flow = IsFlatNumberList(v);
      bool matrix = !v.items().empty();
      for (const Value& row : v.items()) matrix = matrix && IsFlatNumberList(row);
      if (flow) out << YAML::Flow;
      if (matrix) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const Value& item : v.items()) Emit(out, item);
      out << YAML::EndSeq;
      break;
    }
    case Value::Type::kMap:
      out << YAML::BeginMap;
      for (const auto& [k, item] : v.entries()) {
        out << YAML::Key << k << YAML::Value;
        Emit(out, item);
      }
      out << YAML::EndMap;
      break;
  }
}

Value FromJson(const nlohmann::json& j) {  // depth already bounded by the parser callback
  switch (j.type()) {
    case nlohmann::json::value_t::null: return Value();
    case nlohmann::json::value_t::boolean: return Value(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return Value(j.get<int64_t>());
    case nlohmann::json::value_t::number_float: return Value(j.get<double>());
    case nlohmann::json::value_t::string: return Value(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      Value v = Value::List();
      for (const auto& item : j) v.Append(FromJson(item));
      return v;
    }
    case nlohmann::json::value_t::object: {
      Value v = Value::Map();
      for (auto it = j.begin(); it != j.end(); ++it) v.Set(it.key(), FromJson(it.value()));
      return v;
    }
    default: return Value();
  }
}

nlohmann::ordered_json ToJsonObject(const Value& v) {
  switch (v.type()) {
    case Value::Type::kNull: return nullptr;
    case Value::Type::kBool: return v.AsBool();
    case Value::Type::kInt: return v.AsInt();
    case Value::Type::kDouble: {
      const double d = v.AsDoubleAllowNonFinite();
      if (!std::isfinite(d)) return nullptr;  // JSON has no NaN/Inf
      return d;
    }
    case Value::Type::kString: return v.AsString();
    case Value::Type::kList: {
      nlohmann::ordered_json a = nlohmann::ordered_json::array();
      for (const Value& item : v.items()) a.push_back(ToJsonObject(item));
      return a;
    }
    case Value::Type::kMap: {
      nlohmann::ordered_json o = nlohmann::ordered_json::object();
      for (const auto& [k, item] : v.entries()) o[k] = ToJsonObject(item);
      return o;
    }
  }
  return nullptr;
}

}  // namespace

Value ParseYaml(const std::string& text, const std::string& source_name) {
  try {
    YAML::Node root = YAML::Load(text);
    ReadBudget budget;
    budget.file = source_name;
    return FromYaml(root, source_name, "", budget);
  } catch (const YAML::Exception& e) {
    throw Error(ExitCode::kConfig, "YAML syntax error: " + e.msg,
                {source_name, e.mark.is_null() ? -1 : e.mark.line + 1,
                 e.mark.is_null() ? -1 : e.mark.column + 1, ""});
  }
}

Value LoadYamlFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw Error(ExitCode::kBadInput,
                std::string("cannot read file: ") + std::strerror(errno), {path});
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return ParseYaml(ss.str(), path);
}

std::string ToYaml(const Value& v) {
  YAML::Emitter out;
  out.SetIndent(2);
  Emit(out, v);
  return std::string(out.c_str()) + "\n";
}

void SaveTextFile(const std::string& path, const std::string& text, bool overwrite) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec))
    throw Error(ExitCode::kBadInput, "is a folder; give a file name to write", {path});
  if (!overwrite && fs::exists(fs::symlink_status(path, ec)))
    throw Error(ExitCode::kOutputExists, "file exists; pass --force to overwrite it", {path});
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) fs::create_directories(parent, ec);
  // A fresh, uniquely named temporary in the target folder (mkstemp creates it
  // with O_EXCL, so a planted file or symlink is never followed), flushed to
  // disk, then renamed over the target: a reader sees the old or the new file,
  // never half of one, and nothing is left behind on failure.
  std::string tmpl = ((parent.empty() ? fs::path(".") : parent) /
                      ("." + fs::path(path).filename().string() + ".XXXXXX"))
                         .string();
  const int fd = ::mkstemp(tmpl.data());
  if (fd < 0)
    throw Error(ExitCode::kBadInput, std::string("cannot write: ") + std::strerror(errno), {path});
  auto fail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmpl.c_str());
    throw Error(ExitCode::kBadInput, what + ": " + std::strerror(err), {path});
  };
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write failed");
    }
    done += static_cast<size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0 || ::fsync(fd) != 0) fail("write failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    throw Error(ExitCode::kBadInput, std::string("write failed: ") + std::strerror(err), {path});
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmpl.c_str());
    throw Error(ExitCode::kBadInput, std::string("cannot replace file: ") + std::strerror(err), {path});
  }
}

Value ParseJson(const std::string& text, const std::string& source_name) {
  // The callback sees every value as it is parsed: the depth and size budgets
  // stop a hostile file before the tree (or our recursive conversion) is built.
  // An Error thrown here passes through the parser unchanged.
  int64_t nodes = 0;
  const nlohmann::json::parser_callback_t budget = [&](int depth, nlohmann::json::parse_event_t event,
                                                       nlohmann::json&) {
    if (event == nlohmann::json::parse_event_t::value || event == nlohmann::json::parse_event_t::object_start ||
        event == nlohmann::json::parse_event_t::array_start) {
      if (depth > kMaxDocumentDepth)
        throw Error(ExitCode::kBadInput,
                    "document nested too deeply: more than " + std::to_string(kMaxDocumentDepth) + " levels",
                    {source_name});
      if (++nodes > kMaxDocumentNodes)
        throw Error(ExitCode::kBadInput,
                    "document too large: more than " + std::to_string(kMaxDocumentNodes) + " values",
                    {source_name});
    }
    return true;
  };
  try {
    Value v = FromJson(nlohmann::json::parse(text, budget));
    v.SetSourceRecursive(source_name);
    return v;
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ExitCode::kBadInput, std::string("JSON syntax error: ") + e.what(), {source_name});
  } catch (const nlohmann::json::exception& e) {  // e.g. out_of_range: number overflow
    throw Error(ExitCode::kBadInput, std::string("JSON value error: ") + e.what(), {source_name});
  }
}

std::string ToJson(const Value& v, int indent) { return ToJsonObject(v).dump(indent); }

Transform ReadTransform(const Value& v, double orthonormal_tol) {
  if (!v.IsList() || (v.size() != 3 && v.size() != 4))
    v.Fail("expected a 4x4 or 3x4 matrix written as a list of rows");
  const Eigen::MatrixXd M = v.AsMatrix(static_cast<int>(v.size()), 4);
  if (M.rows() == 4) {
    const Eigen::RowVector4d bottom = M.row(3);
    if ((bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
      v[3].Fail("bottom row of a rigid transform must be [0, 0, 0, 1]");
  }
  const Eigen::Matrix3d R = M.block<3, 3>(0, 0);
  const double err = OrthonormalityError(R);
  if (!(err <= orthonormal_tol)) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "rotation part is not orthonormal: max |R^T R - I| or |det R - 1| = %.3g "
                  "(tolerance %.1g)",
                  err, orthonormal_tol);
    v.Fail(buf, ExitCode::kBadInput);
  }
  return MakeTransform(Orthonormalize(R), M.block<3, 1>(0, 3));
}

Value MatrixToValue(const Eigen::MatrixXd& M) {
  Value rows = Value::List();
  for (int r = 0; r < M.rows(); ++r) {
    Value row = Value::List();
    for (int c = 0; c < M.cols(); ++c) row.Append(Value(M(r, c)));
    rows.Append(std::move(row));
  }
  return rows;
}

Value TransformToValue(const Transform& T) { return MatrixToValue(T.matrix()); }

Value VectorToValue(const Eigen::VectorXd& v) {
  Value list = Value::List();
  for (int i = 0; i < v.size(); ++i) list.Append(Value(v[i]));
  return list;
}

}  // namespace vgrasp
