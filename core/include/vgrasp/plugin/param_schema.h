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

#include <string>
#include <vector>

#include "vgrasp/io/value.h"

namespace vgrasp {

enum class ParamType { kNumber, kInteger, kBool, kString, kNumberList, kStringList, kMap, kAny };
std::string ParamTypeName(ParamType t);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kAny;
  Value default_value;   // Null + required=true: must be given
  bool required = false;
  std::string doc;
  std::vector<std::string> choices;  // for strings: allowed values (empty: any)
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
  // problem: unknown keys (naming the valid ones), wrong types, bad choices,
  // missing required keys. `context` prefixes messages, e.g. "pose_estimator/ippe".
  Value Validate(const Value& params, const std::string& context) const;

  Value ToValue() const;  // for `vgrasp plugins --json`

 private:
  std::vector<ParamSpec> specs_;
};

}  // namespace vgrasp
