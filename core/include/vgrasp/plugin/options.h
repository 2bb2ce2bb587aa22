// Typed component options: a plain struct with its defaults in the declaration and
// one `Fields()` that names every member once, with its key, doc and valid range.
// Both the parameter schema (defaults and help for `vgrasp plugins`, the registry's
// validation) and the parsing (`OptionsFromValue`) are generated from it, so the
// two cannot disagree. Options are parsed once, in the component's constructor,
// so a bad value is an Error(kConfig) naming the key before the robot moves
// (the shape of Ceres' `Solver::Options`, never looked up by string in a loop).
//
//   struct ApproachOptions {
//     double gain = 0.6;                         // 1/s
//     int settle_cycles = 5;
//     ComponentChoice detector{"color_marks"};
//     template <class F> void Fields(F& f) {
//       f.Number("gain", gain, "K of eq. 42 (1/s)", Range::Positive());
//       f.Integer("settle_cycles", settle_cycles, "cycles within tolerance", Range::AtLeast(1));
//       f.Component("detector", detector, "detector of the red mark");
//     }
//     // Optional: cross-field checks, e.g. "min < max".
//     void Check(OptionProblems& p) const { if (...) p.Add("gain", "must be below ..."); }
//   };
//   ParamSchema s = SchemaFor<ApproachOptions>();                  // in Schema()
//   ApproachOptions o = OptionsFromValue<ApproachOptions>(params, "stage_controller/approach");
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "vgrasp/error.h"
#include "vgrasp/io/value.h"
#include "vgrasp/plugin/param_schema.h"

namespace vgrasp {

// A component chosen by name, with its own parameters (`key` and `key_params`).
// Empty params: the choosing component's defaults apply.
struct ComponentChoice {
  std::string name;
  Value params = Value::Map();
  ComponentChoice() = default;
  explicit ComponentChoice(std::string n, Value p = Value::Map())
      : name(std::move(n)), params(std::move(p)) {}
};

// Problems found in an options struct, each naming its key.
class OptionProblems {
 public:
  OptionProblems(const Value* params, std::string context)
      : params_(params), context_(std::move(context)) {}
  void Add(const std::string& key, const std::string& message);
  bool empty() const { return problems_.empty(); }
  void ThrowIfAny() const { problems_.ThrowIfAny(ExitCode::kConfig); }
  const std::string& context() const { return context_; }

 private:
  const Value* params_;
  std::string context_;
  ProblemList problems_;
};

namespace internal {

class SchemaFields {
 public:
  explicit SchemaFields(ParamSchema* schema) : s_(schema) {}
  void Number(const std::string& k, double& v, const std::string& doc, Range r = Range::Any()) {
    ParamSpec spec{k, ParamType::kNumber, Value(v), false, doc, {}};
    spec.range = r;
    s_->Add(std::move(spec));
  }
  void Number(const std::string& k, std::optional<double>& v, const std::string& doc,
              Range r = Range::Any()) {
    ParamSpec spec{k, ParamType::kNumber, v ? Value(*v) : Value(), false, doc, {}};
    spec.range = r;
    s_->Add(std::move(spec));
  }
  template <class Int, class = std::enable_if_t<std::is_integral_v<Int>>>
  void Integer(const std::string& k, Int& v, const std::string& doc, Range r = Range::Any()) {
    ParamSpec spec{k, ParamType::kInteger, Value(static_cast<int64_t>(v)), false, doc, {}};
    spec.range = r.Within(static_cast<double>(std::numeric_limits<Int>::lowest()),
                          static_cast<double>(std::numeric_limits<Int>::max()));
    s_->Add(std::move(spec));
  }
  void Bool(const std::string& k, bool& v, const std::string& doc) { s_->Bool(k, v, doc); }
  void String(const std::string& k, std::string& v, const std::string& doc,
              std::vector<std::string> choices = {}) {
    s_->String(k, v, doc, std::move(choices));
  }
  void NumberList(const std::string& k, std::vector<double>& v, const std::string& doc,
                  Range each = Range::Any(), int size = -1) {
    Value list = Value::List();
    for (double d : v) list.Append(Value(d));
    ParamSpec spec{k, ParamType::kNumberList, list, false, doc, {}};
    spec.range = each;
    spec.list_size = size;
    s_->Add(std::move(spec));
  }
  template <int N>
  void Vector(const std::string& k, Eigen::Matrix<double, N, 1>& v, const std::string& doc,
              Range each = Range::Any()) {
    std::vector<double> d(v.data(), v.data() + v.size());
    NumberList(k, d, doc, each, N);
  }
  void StringList(const std::string& k, std::vector<std::string>& v, const std::string& doc) {
    s_->StringList(k, v, doc);
  }
  // A free-form map (e.g. a nested document read by a core type's own reader).
  void Map(const std::string& k, Value& v, const std::string& doc) {
    s_->Add({k, ParamType::kMap, v.IsMap() && v.size() > 0 ? v : Value(), false, doc, {}});
  }
  void Component(const std::string& k, ComponentChoice& c, const std::string& doc) {
    s_->String(k, c.name, doc + " (component name)");
    s_->Add({k + "_params", ParamType::kMap, c.params.size() > 0 ? c.params : Value(), false,
             "parameters of " + k + " (default: the component's own defaults)", {}});
  }

 private:
  ParamSchema* s_;
};

class ReadFields {
 public:
  // `params` has passed the schema (types, ranges, keys): this only reads.
  explicit ReadFields(const Value& params) : p_(params) {}
  void Number(const std::string& k, double& v, const std::string& doc, Range r = Range::Any());
  void Number(const std::string& k, std::optional<double>& v, const std::string& doc,
              Range r = Range::Any());
  template <class Int, class = std::enable_if_t<std::is_integral_v<Int>>>
  void Integer(const std::string& k, Int& v, const std::string&, Range = Range::Any()) {
    // The schema has checked the value against the type's range already.
    if (const Value* x = Find(k)) v = static_cast<Int>(x->AsInt());
  }
  void Bool(const std::string& k, bool& v, const std::string& doc);
  void String(const std::string& k, std::string& v, const std::string& doc,
              std::vector<std::string> choices = {});
  void NumberList(const std::string& k, std::vector<double>& v, const std::string& doc,
                  Range each = Range::Any(), int size = -1);
  template <int N>
  void Vector(const std::string& k, Eigen::Matrix<double, N, 1>& v, const std::string& doc,
              Range each = Range::Any()) {
    std::vector<double> d(v.data(), v.data() + v.size());
    NumberList(k, d, doc, each, N);
    if (static_cast<int>(d.size()) == N)
      for (int i = 0; i < N; ++i) v[i] = d[static_cast<size_t>(i)];
  }
  void StringList(const std::string& k, std::vector<std::string>& v, const std::string& doc);
  void Map(const std::string& k, Value& v, const std::string& doc);
  void Component(const std::string& k, ComponentChoice& c, const std::string& doc);

 private:
  const Value* Find(const std::string& k) const;  // nullptr: absent, keep the default
  const Value& p_;
};

template <class O, class = void>
struct HasCheck : std::false_type {};
template <class O>
struct HasCheck<O, std::void_t<decltype(std::declval<const O&>().Check(
                       std::declval<OptionProblems&>()))>> : std::true_type {};

}  // namespace internal

// The schema of an options struct: its defaults, docs and ranges.
template <class Options>
ParamSchema SchemaFor() {
  ParamSchema schema;
  Options defaults;
  internal::SchemaFields f(&schema);
  defaults.Fields(f);
  return schema;
}

// Parses `params` (a map; keys absent keep the declared defaults) into Options.
// Throws Error(kConfig) listing every problem — unknown key (naming the valid
// ones), wrong type, NaN/Inf, out of range, bad choice, a failed Check() — each
// with `context` ("stage_controller/approach"), the key and the file:line.
template <class Options>
Options OptionsFromValue(const Value& params, const std::string& context) {
  // Types and unknown keys first, through the same schema the registry uses.
  const Value checked = SchemaFor<Options>().Validate(params, context);
  Options options;
  OptionProblems problems(&params, context);
  internal::ReadFields f(checked);
  options.Fields(f);
  if constexpr (internal::HasCheck<Options>::value) {
    if (problems.empty()) options.Check(problems);
  }
  problems.ThrowIfAny();
  return options;
}

}  // namespace vgrasp
