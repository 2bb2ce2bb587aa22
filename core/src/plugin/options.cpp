#include "vgrasp/plugin/options.h"

#include <algorithm>

namespace vgrasp {

void OptionProblems::Add(const std::string& key, const std::string& message) {
  ErrorContext where;
  if (params_ && params_->IsMap()) {
    if (const Value* v = params_->Find(key)) where = v->where();
    else where = params_->where();
  }
  if (where.key.empty()) where.key = key;
  problems_.Add(context_ + ": parameter '" + key + "' " + message, where);
}

namespace internal {

// The schema has already checked types, ranges and unknown keys: what is left is
// reading. Absent keys keep the declared default.
const Value* ReadFields::Find(const std::string& k, bool (Value::*is)() const, const char* type) {
  const Value* v = p_.Find(k);
  if (!v || v->IsNull()) return nullptr;
  if (!(v->*is)()) {
    problems_->Add(k, std::string("must be a ") + type + ", found " + Value::TypeName(v->type()));
    return nullptr;
  }
  return v;
}

void ReadFields::Number(const std::string& k, double& v, const std::string&, Range) {
  if (const Value* x = Find(k, &Value::IsNumber, "number")) v = x->AsDouble();
}

void ReadFields::Number(const std::string& k, std::optional<double>& v, const std::string&, Range) {
  if (const Value* x = Find(k, &Value::IsNumber, "number")) v = x->AsDouble();
}

bool ReadFields::ReadInteger(const std::string& k, Range, int64_t* out) {
  const Value* x = Find(k, &Value::IsInt, "integer");
  if (!x) return false;
  *out = x->AsInt();
  return true;
}

void ReadFields::Bool(const std::string& k, bool& v, const std::string&) {
  if (const Value* x = Find(k, &Value::IsBool, "bool")) v = x->AsBool();
}

void ReadFields::String(const std::string& k, std::string& v, const std::string&,
                        std::vector<std::string>) {
  if (const Value* x = Find(k, &Value::IsString, "string")) v = x->AsString();
}

void ReadFields::NumberList(const std::string& k, std::vector<double>& v, const std::string&, Range,
                            int) {
  if (const Value* x = Find(k, &Value::IsList, "number list")) v = x->AsDoubleList();
}

void ReadFields::StringList(const std::string& k, std::vector<std::string>& v, const std::string&) {
  if (const Value* x = Find(k, &Value::IsList, "string list")) v = x->AsStringList();
}

void ReadFields::Map(const std::string& k, Value& v, const std::string&) {
  if (const Value* x = Find(k, &Value::IsMap, "map")) v = *x;
}

void ReadFields::Component(const std::string& k, ComponentChoice& c, const std::string&) {
  if (const Value* x = Find(k, &Value::IsString, "string")) c.name = x->AsString();
  if (const Value* x = Find(k + "_params", &Value::IsMap, "map")) c.params = *x;
}

}  // namespace internal
}  // namespace vgrasp
