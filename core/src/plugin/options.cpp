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
const Value* ReadFields::Find(const std::string& k) const {
  const Value* v = p_.Find(k);
  return v && !v->IsNull() ? v : nullptr;
}

void ReadFields::Number(const std::string& k, double& v, const std::string&, Range) {
  if (const Value* x = Find(k)) v = x->AsDouble();
}

void ReadFields::Number(const std::string& k, std::optional<double>& v, const std::string&, Range) {
  if (const Value* x = Find(k)) v = x->AsDouble();
}

void ReadFields::Bool(const std::string& k, bool& v, const std::string&) {
  if (const Value* x = Find(k)) v = x->AsBool();
}

void ReadFields::String(const std::string& k, std::string& v, const std::string&,
                        std::vector<std::string>) {
  if (const Value* x = Find(k)) v = x->AsString();
}

void ReadFields::NumberList(const std::string& k, std::vector<double>& v, const std::string&, Range,
                            int) {
  if (const Value* x = Find(k)) v = x->AsDoubleList();
}

void ReadFields::StringList(const std::string& k, std::vector<std::string>& v, const std::string&) {
  if (const Value* x = Find(k)) v = x->AsStringList();
}

void ReadFields::Map(const std::string& k, Value& v, const std::string&) {
  if (const Value* x = Find(k)) v = *x;
}

void ReadFields::Component(const std::string& k, ComponentChoice& c, const std::string&) {
  if (const Value* x = Find(k)) c.name = x->AsString();
  if (const Value* x = Find(k + "_params")) c.params = *x;
}

}  // namespace internal
}  // namespace vgrasp
