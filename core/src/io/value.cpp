#include "vgrasp/io/value.h"

#include <cmath>
#include <sstream>

namespace vgrasp {

Value::Value(bool b) : type_(Type::kBool), bool_(b) {}
Value::Value(int i) : type_(Type::kInt), int_(i) {}
Value::Value(int64_t i) : type_(Type::kInt), int_(i) {}
Value::Value(double d) : type_(Type::kDouble), double_(d) {}
Value::Value(const char* s) : type_(Type::kString), string_(s) {}
Value::Value(std::string s) : type_(Type::kString), string_(std::move(s)) {}

Value Value::List(std::vector<Value> items) {
  Value v;
  v.type_ = Type::kList;
  v.list_ = std::move(items);
  return v;
}

Value Value::Map() {
  Value v;
  v.type_ = Type::kMap;
  return v;
}

std::string Value::TypeName(Type t) {
  switch (t) {
    case Type::kNull: return "null";
    case Type::kBool: return "bool";
    case Type::kInt: return "integer";
    case Type::kDouble: return "number";
    case Type::kString: return "string";
    case Type::kList: return "list";
    case Type::kMap: return "map";
  }
  return "?";
}

void Value::Fail(const std::string& message, ExitCode code) const {
  throw Error(code, message, where_);
}

bool Value::AsBool() const {
  if (type_ != Type::kBool) Fail("expected true/false, found " + TypeName(type_));
  return bool_;
}

int64_t Value::AsInt() const {
  if (type_ == Type::kInt) return int_;
  if (type_ == Type::kDouble && std::isfinite(double_) && double_ == std::floor(double_) &&
      std::abs(double_) < 9e15)
    return static_cast<int64_t>(double_);
  Fail("expected an integer, found " + TypeName(type_));
}

double Value::AsDoubleAllowNonFinite() const {
  if (type_ == Type::kDouble) return double_;
  if (type_ == Type::kInt) return static_cast<double>(int_);
  Fail("expected a number, found " + TypeName(type_) +
       (type_ == Type::kString ? " \"" + string_ + "\"" : ""));
}

double Value::AsDouble() const {
  const double d = AsDoubleAllowNonFinite();
  if (!std::isfinite(d)) Fail("expected a finite number, found " + std::to_string(d));
  return d;
}

const std::string& Value::AsString() const {
  if (type_ != Type::kString) Fail("expected a string, found " + TypeName(type_));
  return string_;
}

std::vector<double> Value::AsDoubleList() const {
  if (type_ != Type::kList) Fail("expected a list of numbers, found " + TypeName(type_));
  std::vector<double> out;
  out.reserve(list_.size());
  for (const Value& item : list_) out.push_back(item.AsDouble());
  return out;
}

std::vector<std::string> Value::AsStringList() const {
  if (type_ != Type::kList) Fail("expected a list of strings, found " + TypeName(type_));
  std::vector<std::string> out;
  for (const Value& item : list_) out.push_back(item.AsString());
  return out;
}

Eigen::MatrixXd Value::AsMatrix(int rows, int cols) const {
  auto shape = [&] {
    std::ostringstream s;
    s << "expected a " << (rows < 0 ? std::string("N") : std::to_string(rows)) << "x"
      << (cols < 0 ? std::string("M") : std::to_string(cols))
      << " matrix written as a list of rows";
    return s.str();
  };
  if (type_ != Type::kList || list_.empty()) Fail(shape());
  if (rows >= 0 && static_cast<int>(list_.size()) != rows)
    Fail(shape() + ", found " + std::to_string(list_.size()) + " rows");
  const Value& first = list_.front();
  if (!first.IsList()) Fail(shape());
  const int n_cols = static_cast<int>(first.size());
  if (cols >= 0 && n_cols != cols)
    Fail(shape() + ", found " + std::to_string(n_cols) + " columns");
  Eigen::MatrixXd M(list_.size(), n_cols);
  for (size_t r = 0; r < list_.size(); ++r) {
    const Value& row = list_[r];
    if (!row.IsList() || static_cast<int>(row.size()) != n_cols)
      row.Fail(shape() + " (row " + std::to_string(r) + " has a different length)");
    for (int c = 0; c < n_cols; ++c) M(r, c) = row.list_[c].AsDouble();
  }
  return M;
}

size_t Value::size() const {
  if (type_ == Type::kList) return list_.size();
  if (type_ == Type::kMap) return map_.size();
  return 0;
}

const Value& Value::operator[](size_t i) const {
  if (type_ != Type::kList) Fail("expected a list, found " + TypeName(type_));
  if (i >= list_.size())
    Fail("index " + std::to_string(i) + " out of range (list has " +
         std::to_string(list_.size()) + " items)");
  return list_[i];
}

Value& Value::Append(Value v) {
  if (type_ == Type::kNull) type_ = Type::kList;
  VGRASP_CHECK(type_ == Type::kList);
  list_.push_back(std::move(v));
  return list_.back();
}

const std::vector<Value>& Value::items() const {
  if (type_ != Type::kList) Fail("expected a list, found " + TypeName(type_));
  return list_;
}

bool Value::Has(const std::string& key) const { return Find(key) != nullptr; }

const Value* Value::Find(const std::string& key) const {
  if (type_ != Type::kMap) return nullptr;
  for (const auto& [k, v] : map_)
    if (k == key) return &v;
  return nullptr;
}

const Value& Value::At(const std::string& key) const {
  if (type_ != Type::kMap) Fail("expected a map with key '" + key + "', found " + TypeName(type_));
  if (const Value* v = Find(key)) return *v;
  ErrorContext where = where_;
  where.key = where.key.empty() ? key : where.key + "." + key;
  throw Error(ExitCode::kConfig, "missing required key", where);
}

Value& Value::Set(const std::string& key, Value v) {
  if (type_ == Type::kNull) type_ = Type::kMap;
  VGRASP_CHECK(type_ == Type::kMap);
  for (auto& [k, existing] : map_)
    if (k == key) return existing = std::move(v);
  map_.emplace_back(key, std::move(v));
  return map_.back().second;
}

bool Value::Erase(const std::string& key) {
  for (auto it = map_.begin(); it != map_.end(); ++it)
    if (it->first == key) {
      map_.erase(it);
      return true;
    }
  return false;
}

std::vector<std::string> Value::Keys() const {
  std::vector<std::string> keys;
  for (const auto& kv : map_) keys.push_back(kv.first);
  return keys;
}

const std::vector<std::pair<std::string, Value>>& Value::entries() const {
  if (type_ != Type::kMap) Fail("expected a map, found " + TypeName(type_));
  return map_;
}

double Value::GetDouble(const std::string& key, double fallback) const {
  const Value* v = Find(key);
  return v && !v->IsNull() ? v->AsDouble() : fallback;
}
int64_t Value::GetInt(const std::string& key, int64_t fallback) const {
  const Value* v = Find(key);
  return v && !v->IsNull() ? v->AsInt() : fallback;
}
bool Value::GetBool(const std::string& key, bool fallback) const {
  const Value* v = Find(key);
  return v && !v->IsNull() ? v->AsBool() : fallback;
}
std::string Value::GetString(const std::string& key, const std::string& fallback) const {
  const Value* v = Find(key);
  return v && !v->IsNull() ? v->AsString() : fallback;
}

void Value::SetSourceRecursive(const std::string& file, const std::string& key_path) {
  where_.file = file;
  where_.key = key_path;
  for (size_t i = 0; i < list_.size(); ++i)
    list_[i].SetSourceRecursive(file, key_path + "[" + std::to_string(i) + "]");
  for (auto& [k, v] : map_) v.SetSourceRecursive(file, key_path.empty() ? k : key_path + "." + k);
}

bool Value::operator==(const Value& o) const {
  if (IsNumber() && o.IsNumber()) {
    if (type_ == Type::kInt && o.type_ == Type::kInt) return int_ == o.int_;
    return AsDoubleAllowNonFinite() == o.AsDoubleAllowNonFinite();
  }
  if (type_ != o.type_) return false;
  switch (type_) {
    case Type::kNull: return true;
    case Type::kBool: return bool_ == o.bool_;
    case Type::kString: return string_ == o.string_;
    case Type::kList: return list_ == o.list_;
    case Type::kMap: return map_ == o.map_;
    default: return false;
  }
}

}  // namespace vgrasp
