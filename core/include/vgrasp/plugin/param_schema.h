// Parameter schemas: every component declares its parameters (name, type,
// default, doc) statically; the registry validates user parameters against it
// before the factory sees them, so factories never meet unknown keys or wrong
// types, and `vgrasp plugins` can print the docs.
//
//   ParamSchema s;
//   s.Number("gain", 0.5, "proportional gain (1/s)")
//    .String("color", "red", "mark colour: red|green|blue")
//    .NumberList("size_mm", {100, 100}, "rectangle width, height (mm)");
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp {

// The valid values of a number (or of each number of a list): an interval with
// open or closed ends. Every number must also be finite.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false, max_open = false;

  static Range Any() { return {}; }
  static Range Positive() { return {0, kInf, true, false}; }      // > 0
  static Range NonNegative() { return {0, kInf, false, false}; }  // >= 0
  static Range AtLeast(double a) { return {a, kInf, false, false}; }
  static Range Above(double a) { return {a, kInf, true, false}; }
  static Range Between(double a, double b) { return {a, b, false, false}; }  // [a, b]
  static Range Fraction() { return {0, 1, true, false}; }          // (0, 1]
  Range Within(double lo, double hi) const;  // intersected with [lo, hi]
  bool Contains(double v) const;             // finite and inside
  bool IsAny() const;
  std::string Describe() const;              // "> 0", "in [0, 1]", ""
  static constexpr double kInf = std::numeric_limits<double>::infinity();
};

enum class ParamType { kNumber, kInteger, kBool, kString, kNumberList, kStringList, kMap, kAny };
std::string ParamTypeName(ParamType t);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kAny;
  Value default_value;   // Null + required=true: must be given
  bool required = false;
  std::string doc;
  std::vector<std::string> choices;  // for strings: allowed values (empty: any)
  Range range;         // numbers, integers, number lists (each element)
  int list_size = -1;  // number lists: required length (-1: any)
};

class ParamSchema {
 public:
  ParamSchema& Number(const std::string& name, double def, const std::string& doc);
  ParamSchema& Integer(const std::string& name, int64_t def, const std::string& doc);
  ParamSchema& Bool(const std::string& name, bool def, const std::string& doc);
  ParamSchema& String(const std::string& name, const std::string& def, const std::string& doc,
                      std::vector<std::string> choices = {});
  ParamSchema& NumberList(const std::string& name, std::vector<double> def, const std::string& doc);
  ParamSchema& StringList(const std::string& name, std::vector<std::string> def,
                          const std::string& doc);
  ParamSchema& Map(const std::string& name, const std::string& doc);   // optional nested map
  ParamSchema& Required(const std::string& name, ParamType type, const std::string& doc);
  ParamSchema& Add(ParamSpec spec);

  const std::vector<ParamSpec>& specs() const { return specs_; }
  const ParamSpec* Find(const std::string& name) const;

  // Returns params with defaults filled in. Throws Error(kConfig) listing every
  // problem: unknown keys (naming the valid ones), wrong types, non-finite or
  // out-of-range numbers, lists of the wrong length, bad choices, missing required keys. `context` prefixes messages, e.g. "pose_estimator/ippe".
  Value Validate(const Value& params, const std::string& context) const;

  Value ToValue() const;  // for `vgrasp plugins --json`

 private:
  std::vector<ParamSpec> specs_;
};

}  // namespace vgrasp
