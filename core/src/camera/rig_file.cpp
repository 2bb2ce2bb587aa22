#include "vgrasp/camera/rig_file.h"

#include "vgrasp/io/resources.h"
#include "vgrasp/io/yaml.h"
#include "vgrasp/plugin/registry.h"

namespace vgrasp {

void ReadImageSize(const Value& v, int* width, int* height) {
  if (!v.IsList() || v.size() != 2 || !v[0].IsInt() || !v[1].IsInt())
    v.Fail("image_size must be a list of two integers [width, height] (pixels)");
  if (v[0].AsInt() <= 0 || v[1].AsInt() <= 0 || v[0].AsInt() > (1 << 20) || v[1].AsInt() > (1 << 20))
    v.Fail("image_size must be positive pixel counts");
  *width = static_cast<int>(v[0].AsInt());
  *height = static_cast<int>(v[1].AsInt());
}

std::unique_ptr<CameraModel> CameraModelFromValue(const Value& cam, int width, int height) {
  if (!cam.IsMap())
    cam.Fail("a camera must be a map {model: <name>, <parameter>: <value>, ...}, found " +
             Value::TypeName(cam.type()));
  const Value& model = cam.At("model");
  if (!model.IsString()) model.Fail("model must be a string naming a camera_model component");
  const Registry& reg = Registry::Default();
  if (!reg.Find(kind::kCameraModel, model.AsString())) {
    std::string available;
    for (const auto& c : reg.Components(kind::kCameraModel))
      available += (available.empty() ? "" : ", ") + c.name;
    if (available.empty()) available = "none loaded (is the plugin path right? see `vgrasp plugins`)";
    model.Fail("unknown camera model '" + model.AsString() + "'; available: " + available);
  }
  for (const char* k : {"width", "height"})
    if (cam.Has(k))
      cam.At(k).Fail(std::string("'") + k + "' is not a camera parameter here: the rig's image_size gives it");
  Value params = cam;
  params.Erase("model");
  params.Set("width", Value(static_cast<int64_t>(width)));
  params.Set("height", Value(static_cast<int64_t>(height)));
  params.SetWhere(cam.where());
  return reg.Create<CameraModel>(model.AsString(), params);
}

StereoRig StereoRigFromValue(const Value& doc) {
  if (!doc.IsMap()) doc.Fail("a rig file must be a map with image_size, left, right, T_right_left");
  if (const Value* units = doc.Find("units"))
    if (!units->IsString() || units->AsString() != "mm")
      units->Fail("rig files are in millimetres: units must be 'mm'");
  int width = 0, height = 0;
  ReadImageSize(doc.At("image_size"), &width, &height);
  // Collect the problems of both cameras and the transform before throwing, so
  // a user sees every mistake in one run. A rig file is configuration: its
  // problems exit with kConfig (plugin failures keep kPlugin).
  ProblemList problems;
  std::unique_ptr<CameraModel> cams[2];
  const char* sides[2] = {"left", "right"};
  ExitCode code = ExitCode::kConfig;
  for (int i = 0; i < 2; ++i) {
    try {
      cams[i] = CameraModelFromValue(doc.At(sides[i]), width, height);
    } catch (const Error& e) {
      for (const auto& p : e.problems()) problems.Add(p.message, p.where);
      if (e.code() != ExitCode::kConfig) code = e.code();
    }
  }
  Transform T_right_left = Transform::Identity();
  try {
    T_right_left = ReadTransform(doc.At("T_right_left"), 1e-3);
  } catch (const Error& e) {
    for (const auto& p : e.problems()) problems.Add(p.message, p.where);
  }
  problems.ThrowIfAny(code);
  StereoRig rig(std::move(cams[0]), std::move(cams[1]), T_right_left);
  rig.set_source(doc.where().file);
  return rig;
}

StereoRig LoadStereoRig(const std::string& spec) {
  return StereoRigFromValue(LoadDocument(spec, "rigs"));
}

Value StereoRigToValue(const StereoRig& rig) {
  Value v = Value::Map();
  v.Set("units", "mm");
  Value size = Value::List();
  size.Append(Value(static_cast<int64_t>(rig.left().width())));
  size.Append(Value(static_cast<int64_t>(rig.left().height())));
  v.Set("image_size", size);
  v.Set("left", rig.left().ToValue());
  v.Set("right", rig.right().ToValue());
  v.Set("T_right_left", TransformToValue(rig.T_right_left()));
  return v;
}

void SaveStereoRig(const std::string& path, const StereoRig& rig, bool overwrite) {
  if (rig.left().width() != rig.right().width() || rig.left().height() != rig.right().height())
    throw Error(ExitCode::kBadInput,
                "cannot save a rig whose cameras have different image sizes in one rig file", {path});
  SaveTextFile(path, ToYaml(StereoRigToValue(rig)), overwrite);
}

}  // namespace vgrasp
