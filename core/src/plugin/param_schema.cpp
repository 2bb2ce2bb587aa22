#include "vgrasp/plugin/param_schema.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vgrasp {

std::string ParamTypeName(ParamType t) {
  switch (t) {
    case ParamType::kNumber: return "number";
    case ParamType::kInteger: return "integer";
    case ParamType::kBool: return "bool";
    case ParamType::kString: return "string";
    case ParamType::kNumberList: return "number list";
    case ParamType::kStringList: return "string list";
    case ParamType::kMap: return "map";
    case ParamType::kAny: return "any";
  }
  return "?";
}

Range Range::Within(double lo, double hi) const {
  Range r = *this;
  if (lo > r.min || (lo == r.min && !r.min_open)) { r.min = std::max(r.min, lo); }
  if (hi < r.max || (hi == r.max && !r.max_open)) { r.max = std::min(r.max, hi); }
  return r;
}

bool Range::Contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

bool Range::IsAny() const { return std::isinf(min) && std::isinf(max); }

static std::string Num(double v) {
  std::ostringstream o;
  o.precision(15);
  o << v;
  return o.str();
}

std::string Range::Describe() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (lo && hi) return std::string("in ") + (min_open ? "(" : "[") + Num(min) + ", " + Num(max) + (max_open ? ")" : "]");
  if (lo) return std::string(min_open ? "> " : ">= ") + Num(min);
  if (hi) return std::string(max_open ? "< " : "<= ") + Num(max);
  return "";
}

ParamSchema& ParamSchema::Add(ParamSpec spec) {
  VGRASP_CHECK(Find(spec.name) == nullptr);  // a schema names each key once
  specs_.push_back(std::move(spec));
  return *this;
}

ParamSchema& ParamSchema::Number(const std::string& n, double def, const std::string& doc) {
  return Add({n, ParamType::kNumber, Value(def), false, doc, {}});
}
ParamSchema& ParamSchema::Integer(const std::string& n, int64_t def, const std::string& doc) {
  return Add({n, ParamType::kInteger, Value(def), false, doc, {}});
}
ParamSchema& ParamSchema::Bool(const std::string& n, bool def, const std::string& doc) {
  return Add({n, ParamType::kBool, Value(def), false, doc, {}});
}
ParamSchema& ParamSchema::String(const std::string& n, const std::string& def,
                                 const std::string& doc, std::vector<std::string> choices) {
  return Add({n, ParamType::kString, Value(def), false, doc, std::move(choices)});
}
ParamSchema& ParamSchema::NumberList(const std::string& n, std::vector<double> def,
                                     const std::string& doc) {
  Value list = Value::List();
  for (double d : def) list.Append(Value(d));
  return Add({n, ParamType::kNumberList, list, false, doc, {}});
}
ParamSchema& ParamSchema::StringList(const std::string& n, std::vector<std::string> def,
                                     const std::string& doc) {
  Value list = Value::List();
  for (auto& s : def) list.Append(Value(s));
  return Add({n, ParamType::kStringList, list, false, doc, {}});
}
ParamSchema& ParamSchema::Map(const std::string& n, const std::string& doc) {
  return Add({n, ParamType::kMap, Value(), false, doc, {}});
}
ParamSchema& ParamSchema::Required(const std::string& n, ParamType type, const std::string& doc) {
  return Add({n, type, Value(), true, doc, {}});
}

const ParamSpec* ParamSchema::Find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

static bool Matches(const Value& v, ParamType t) {
  switch (t) {
    case ParamType::kNumber: return v.IsNumber();
    case ParamType::kInteger: return v.IsInt();
    case ParamType::kBool: return v.IsBool();
    case ParamType::kString: return v.IsString();
    case ParamType::kNumberList:
      if (!v.IsList()) return false;
      return std::all_of(v.items().begin(), v.items().end(), [](const Value& i) { return i.IsNumber(); });
    case ParamType::kStringList:
      if (!v.IsList()) return false;
      return std::all_of(v.items().begin(), v.items().end(), [](const Value& i) { return i.IsString(); });
    case ParamType::kMap: return v.IsMap();
    case ParamType::kAny: return true;
  }
  return false;
}

// Finite, inside the range, the right list length; "" when fine.
static std::string CheckNumbers(const Value& v, const ParamSpec& spec) {
  const std::string range = spec.range.Describe();
  auto check = [&](double d, std::string what) -> std::string {
    if (!what.empty()) what += " ";
    if (!std::isfinite(d)) return what + "must be a finite number, found " + Num(d);
    if (!spec.range.Contains(d)) return what + "must be " + range + ", found " + Num(d);
    return "";
  };
  switch (spec.type) {
    case ParamType::kNumber: return check(v.AsDoubleAllowNonFinite(), "");
    case ParamType::kInteger: return check(static_cast<double>(v.AsInt()), "");
    case ParamType::kNumberList: {
      if (spec.list_size >= 0 && static_cast<int>(v.size()) != spec.list_size)
        return "must have " + std::to_string(spec.list_size) + " numbers, found " + std::to_string(v.size());
      for (size_t i = 0; i < v.size(); ++i)
        if (std::string bad = check(v[i].AsDoubleAllowNonFinite(), "element " + std::to_string(i)); !bad.empty())
          return bad;
      return "";
    }
    default: return "";
  }
}

Value ParamSchema::Validate(const Value& params, const std::string& context) const {
  ProblemList problems;
  auto where = [&](const Value& v, const std::string& key) {
    ErrorContext w = v.where();
    if (w.key.empty()) w.key = key;
    return w;
  };
  if (!params.IsNull() && !params.IsMap()) {
    problems.Add(context + ": parameters must be a map, found " + Value::TypeName(params.type()),
                 params.where());
    problems.ThrowIfAny(ExitCode::kConfig);
  }
  std::string valid;
  for (const auto& s : specs_) valid += (valid.empty() ? "" : ", ") + s.name;
  if (valid.empty()) valid = "(none)";

  Value out = Value::Map();
  out.SetWhere(params.where());
  if (params.IsMap()) {
    for (const auto& [key, v] : params.entries()) {
      const ParamSpec* spec = Find(key);
      if (!spec) {
        problems.Add(context + ": unknown parameter '" + key + "'; valid parameters: " + valid,
                     where(v, key));
        continue;
      }
      if (!Matches(v, spec->type)) {
        problems.Add(context + ": parameter '" + key + "' must be " + (spec->type == ParamType::kInteger ? "an " : "a ") + ParamTypeName(spec->type) +
                         ", found " + Value::TypeName(v.type()),
                     where(v, key));
        continue;
      }
      if (!spec->choices.empty() &&
          std::find(spec->choices.begin(), spec->choices.end(), v.AsString()) == spec->choices.end()) {
        std::string options;
        for (const auto& c : spec->choices) options += (options.empty() ? "" : ", ") + c;
        problems.Add(context + ": parameter '" + key + "' is '" + v.AsString() +
                         "'; choose one of: " + options,
                     where(v, key));
        continue;
      }
      if (const std::string bad = CheckNumbers(v, *spec); !bad.empty()) {
        problems.Add(context + ": parameter '" + key + "' " + bad, where(v, key));
        continue;
      }
      out.Set(key, v);
    }
  }
  for (const auto& spec : specs_) {
    if (out.Has(spec.name) || (params.IsMap() && params.Has(spec.name))) continue;
    if (spec.required) {
      problems.Add(context + ": missing required parameter '" + spec.name + "' (" + spec.doc + ")",
                   params.where());
    } else if (!spec.default_value.IsNull()) {
      out.Set(spec.name, spec.default_value);
    }
  }
  problems.ThrowIfAny(ExitCode::kConfig);
  return out;
}

Value ParamSchema::ToValue() const {
  Value list = Value::List();
  for (const auto& s : specs_) {
    Value p = Value::Map();
    p.Set("name", s.name);
    p.Set("type", ParamTypeName(s.type));
    p.Set("default", s.default_value);
    p.Set("required", s.required);
    p.Set("doc", s.doc);
    if (!s.range.IsAny()) p.Set("range", s.range.Describe());
    if (s.list_size >= 0) p.Set("size", s.list_size);
    if (!s.choices.empty()) {
      Value c = Value::List();
      for (const auto& ch : s.choices) c.Append(Value(ch));
      p.Set("choices", c);
    }
    list.Append(std::move(p));
  }
  return list;
}

}  // namespace vgrasp
