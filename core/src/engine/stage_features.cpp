#include "vgrasp/engine/stage_features.h"

namespace vgrasp {
namespace {

Value Vec3(const Eigen::Vector3d& v) { return Value::List({Value(v.x()), Value(v.y()), Value(v.z())}); }

std::optional<Eigen::Vector3d> Vec3From(const Value* v) {
  if (!v) return std::nullopt;
  const auto d = v->AsDoubleList();
  if (d.size() != 3) v->Fail("expected 3 numbers");
  return Eigen::Vector3d(d[0], d[1], d[2]);
}

// Member order is the recordings' (files written before the typed report).
Value CameraToValue(const CameraFeatures& c) {
  Value v = Value::Map();
  if (c.blob) {
    Value b = Value::Map();
    b.Set("u", c.blob->centroid.x());
    b.Set("v", c.blob->centroid.y());
    b.Set("area_px", c.blob->area_px);
    b.Set("angle_rad", c.blob->angle_rad);
    v.Set("blob", b);
  }
  if (c.quad) {
    Value corners = Value::List();
    for (const auto& p : *c.quad) corners.Append(Value::List({Value(p.x()), Value(p.y())}));
    v.Set("quad", corners);
  }
  if (!c.message.empty()) v.Set("message", c.message);
  if (c.window) {
    const ImageRect& w = *c.window;
    v.Set("window", Value::List({Value(int64_t(w.x)), Value(int64_t(w.y)), Value(int64_t(w.width)), Value(int64_t(w.height))}));
  }
  if (!c.tilt_message.empty()) v.Set("tilt_message", c.tilt_message);
  if (c.normal_in_cam) v.Set("normal_in_cam", Vec3(*c.normal_in_cam));
  if (c.p_mark_in_cam_mm) v.Set("p_mark_in_cam_mm", Vec3(*c.p_mark_in_cam_mm));
  return v;
}

CameraFeatures CameraFromValue(const Value& v) {
  CameraFeatures c;
  if (const Value* b = v.Find("blob")) {
    Blob blob;
    blob.centroid = Eigen::Vector2d(b->At("u").AsDouble(), b->At("v").AsDouble());
    blob.area_px = b->GetDouble("area_px", 0);
    blob.angle_rad = b->GetDouble("angle_rad", 0);
    c.blob = blob;
  }
  if (const Value* q = v.Find("quad")) {
    if (q->size() != 4) q->Fail("quad: expected 4 corners");
    std::array<Eigen::Vector2d, 4> corners;
    for (size_t k = 0; k < 4; ++k) corners[k] = Eigen::Vector2d((*q)[k][0].AsDouble(), (*q)[k][1].AsDouble());
    c.quad = corners;
  }
  c.message = v.GetString("message", "");
  if (const Value* w = v.Find("window")) {
    if (w->size() != 4) w->Fail("window: expected [x, y, width, height]");
    c.window = ImageRect{static_cast<int>((*w)[0].AsInt()), static_cast<int>((*w)[1].AsInt()),
                         static_cast<int>((*w)[2].AsInt()), static_cast<int>((*w)[3].AsInt())};
  }
  c.tilt_message = v.GetString("tilt_message", "");
  c.normal_in_cam = Vec3From(v.Find("normal_in_cam"));
  c.p_mark_in_cam_mm = Vec3From(v.Find("p_mark_in_cam_mm"));
  return c;
}

}  // namespace

Value FeaturesToValue(const FeatureReport& report) {
  Value v = Value::Map();
  for (const auto& [camera, c] : report) v.Set(camera, CameraToValue(c));
  return v;
}

FeatureReport FeaturesFromValue(const Value& features) {
  FeatureReport report;
  if (!features.IsMap()) return report;
  for (const auto& [camera, c] : features.entries())
    if (c.IsMap()) report[camera] = CameraFromValue(c);
  return report;
}

}  // namespace vgrasp
