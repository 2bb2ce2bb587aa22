// YAML and JSON in and out of vgrasp::Value, and matrices/transforms in files.
//
// Every node read from a file remembers its file and line; errors name them.
// Matrices are written as lists of rows: [[r11, r12, r13, tx], ..., [0, 0, 0, 1]].
// Translations are millimetres (files say `units: mm`).
//
//   Value rig = vgrasp::LoadYamlFile("resources/rigs/chapter2007.yaml");
//   Transform T_right_left = vgrasp::ReadTransform(rig.At("T_right_left"));
#pragma once

#include <cstdint>
#include <string>

#include "vgrasp/io/value.h"
#include "vgrasp/math/rigid_transform.h"

namespace vgrasp {

// Bounds on any document read (YAML, JSON): nesting depth and number of values
// (YAML aliases counted as expanded). Beyond them: Error(kBadInput) naming the file
// and line. They stop hostile files; real documents stay far below.
inline constexpr int kMaxDocumentDepth = 128;
inline constexpr int64_t kMaxDocumentNodes = 4'000'000;

// Throws Error(kBadInput) if the file cannot be read, Error(kConfig) on syntax
// errors (with line and column).
Value LoadYamlFile(const std::string& path);
Value ParseYaml(const std::string& text, const std::string& source_name = "<string>");
std::string ToYaml(const Value& v);
// Writes `text` (any bytes: YAML, PNG, ...) atomically: a unique temporary in the
// target folder (mkstemp, never following a planted link), fsync, rename; nothing
// is left behind on failure. Refuses to replace an existing file unless overwrite
// is true: Error(kOutputExists) naming it; a folder as target is Error(kBadInput).
void SaveTextFile(const std::string& path, const std::string& text, bool overwrite);

// JSON (for --json output and recordings).
Value ParseJson(const std::string& text, const std::string& source_name = "<string>");
std::string ToJson(const Value& v, int indent = -1);  // -1: one line

// A 4x4 (bottom row must be [0 0 0 1] within 1e-9) or 3x4 matrix whose rotation
// is orthonormal within `orthonormal_tol`; the rotation is re-orthonormalised.
// Errors name file, line and key, and say by how much the matrix is off.
Transform ReadTransform(const Value& v, double orthonormal_tol = 1e-3);
Value TransformToValue(const Transform& T);  // 4 rows of 4
Value MatrixToValue(const Eigen::MatrixXd& M);
Value VectorToValue(const Eigen::VectorXd& v);

}  // namespace vgrasp
