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

#include "vgrasp/math/rotation.h"

namespace vgrasp {
namespace {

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
  return false;
}

Value FromYaml(const YAML::Node& node, const std::string& file, const std::string& key) {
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
      } else if (!ParseNumber(s, &v)) {
        v = Value(s);
      }
      break;
    }
    case YAML::NodeType::Sequence: {
      v = Value::List();
      size_t i = 0;
      for (const auto& item : node) v.Append(FromYaml(item, file, key + "[" + std::to_string(i++) + "]"));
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
        v.Set(k, FromYaml(kv.second, file, child_key));
      }
      break;
    }
  }
  const YAML::Mark m = node.Mark();
  v.SetWhere({file, m.is_null() ? -1 : m.line + 1, m.is_null() ? -1 : m.column + 1, key});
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
  return s.empty() || ParseNumber(s, &tmp) || s == "true" || s == "false" || s == "~" ||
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

Value FromJson(const nlohmann::json& j) {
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
    return FromYaml(root, source_name, "");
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
  if (!overwrite && fs::exists(path)) {
    throw Error(ExitCode::kOutputExists, "file exists; pass --force to overwrite it", {path});
  }
  const fs::path parent = fs::path(path).parent_path();
  std::error_code ec;
  if (!parent.empty()) fs::create_directories(parent, ec);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(ExitCode::kBadInput, std::string("cannot write: ") + std::strerror(errno), {path});
    out << text;
    if (!out) throw Error(ExitCode::kBadInput, "write failed", {path});
  }
  fs::rename(tmp, path, ec);
  if (ec) throw Error(ExitCode::kBadInput, "cannot replace file: " + ec.message(), {path});
}

Value ParseJson(const std::string& text, const std::string& source_name) {
  try {
    Value v = FromJson(nlohmann::json::parse(text));
    v.SetSourceRecursive(source_name);
    return v;
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ExitCode::kBadInput, std::string("JSON syntax error: ") + e.what(), {source_name});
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
