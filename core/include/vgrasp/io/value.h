// vgrasp::Value — a small document tree (null, bool, number, string, list, map)
// that remembers where each node came from (file and line), so any consumer can
// report "rig.yaml:4: left.kx: expected a number".
//
// It is what plugins receive as parameters and what scenario/rig/dataset readers
// walk; it keeps yaml-cpp out of our public headers. Maps keep insertion order.
//
//   const Value& cam = doc.At("left");          // throws Error naming the key
//   double kx = cam.At("kx").AsDouble();        // throws naming file:line and key
//   double gain = params.GetDouble("gain", 0.5);
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "vgrasp/error.h"

namespace vgrasp {

class Value {
 public:
  enum class Type { kNull, kBool, kInt, kDouble, kString, kList, kMap };

  Value() = default;
  Value(std::nullptr_t) {}
  Value(bool b);
  Value(int i);
  Value(int64_t i);
  Value(double d);
  Value(const char* s);
  Value(std::string s);
  static Value List(std::vector<Value> items = {});
  static Value Map();

  Type type() const { return type_; }
  bool IsNull() const { return type_ == Type::kNull; }
  bool IsBool() const { return type_ == Type::kBool; }
  bool IsNumber() const { return type_ == Type::kInt || type_ == Type::kDouble; }
  bool IsInt() const { return type_ == Type::kInt; }
  bool IsString() const { return type_ == Type::kString; }
  bool IsList() const { return type_ == Type::kList; }
  bool IsMap() const { return type_ == Type::kMap; }
  static std::string TypeName(Type t);

  // Typed access; throw Error(kConfig) naming file, line and key on mismatch.
  bool AsBool() const;
  int64_t AsInt() const;
  double AsDouble() const;   // ints convert; NaN/Inf rejected unless allow_nonfinite
  double AsDoubleAllowNonFinite() const;
  const std::string& AsString() const;
  std::vector<double> AsDoubleList() const;
  std::vector<std::string> AsStringList() const;
  // A list of `rows` lists of `cols` numbers (rows/cols < 0: any).
  Eigen::MatrixXd AsMatrix(int rows = -1, int cols = -1) const;

  // Lists.
  size_t size() const;  // list length or map size, 0 otherwise
  const Value& operator[](size_t i) const;
  Value& Append(Value v);
  const std::vector<Value>& items() const;

  // Maps.
  bool Has(const std::string& key) const;
  const Value& At(const std::string& key) const;  // throws "missing key"
  const Value* Find(const std::string& key) const;  // nullptr when absent
  Value& Set(const std::string& key, Value v);      // insert or replace
  bool Erase(const std::string& key);
  std::vector<std::string> Keys() const;
  const std::vector<std::pair<std::string, Value>>& entries() const;

  // Convenience getters with defaults for optional keys (type still checked).
  double GetDouble(const std::string& key, double fallback) const;
  int64_t GetInt(const std::string& key, int64_t fallback) const;
  bool GetBool(const std::string& key, bool fallback) const;
  std::string GetString(const std::string& key, const std::string& fallback) const;

  // Provenance: file, line and dotted key path of this node.
  const ErrorContext& where() const { return where_; }
  void SetWhere(ErrorContext where) { where_ = std::move(where); }
  // Propagate file and key paths to every child (after building a tree by hand).
  void SetSourceRecursive(const std::string& file, const std::string& key_path = "");
  // Throws Error(code) with `message`, located at this node.
  [[noreturn]] void Fail(const std::string& message, ExitCode code = ExitCode::kConfig) const;

  bool operator==(const Value& other) const;  // structural, ignores provenance
  bool operator!=(const Value& other) const { return !(*this == other); }

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  int64_t int_ = 0;
  double double_ = 0;
  std::string string_;
  std::vector<Value> list_;
  std::vector<std::pair<std::string, Value>> map_;
  ErrorContext where_;
};

}  // namespace vgrasp
