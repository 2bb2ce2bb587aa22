#include "vgrasp_ui/scene_view.h"

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkAxesActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyLine.h>
#include <vtkCaptionActor2D.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>

#include <map>

namespace vgrasp::ui {

struct SceneView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  std::map<std::string, vtkSmartPointer<vtkAxesActor>> frames;
  std::map<std::string, vtkSmartPointer<vtkActor>> lines;
};

SceneView::SceneView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.12, 0.13, 0.16);
  impl_->renderer->SetBackground2(0.30, 0.32, 0.38);
  impl_->renderer->GradientBackgroundOn();
  layout->addWidget(impl_->widget);

  // Floor grid: 10 m x 10 m, 0.5 m cells, in the world frame (z up, mm).
  vtkNew<vtkPlaneSource> floor;
  floor->SetOrigin(-5000, -5000, 0);
  floor->SetPoint1(5000, -5000, 0);
  floor->SetPoint2(-5000, 5000, 0);
  floor->SetResolution(20, 20);
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(floor->GetOutputPort());
  vtkNew<vtkActor> grid;
  grid->SetMapper(mapper);
  grid->GetProperty()->SetRepresentationToWireframe();
  grid->GetProperty()->SetColor(0.55, 0.58, 0.62);
  grid->GetProperty()->LightingOff();
  impl_->renderer->AddActor(grid);
  SetFrame("world", Transform::Identity(), 400);
  ResetCamera();
}

SceneView::~SceneView() = default;

void SceneView::SetFrame(const std::string& frame, const Transform& T_world_frame, double length_mm) {
  auto& axes = impl_->frames[frame];
  if (!axes) {
    axes = vtkSmartPointer<vtkAxesActor>::New();
    axes->SetXAxisLabelText(frame.c_str());
    axes->SetYAxisLabelText("");
    axes->SetZAxisLabelText("");
    for (vtkCaptionActor2D* cap : {axes->GetXAxisCaptionActor2D(), axes->GetYAxisCaptionActor2D(),
                                   axes->GetZAxisCaptionActor2D()}) {
      cap->GetTextActor()->SetTextScaleModeToNone();
      cap->GetCaptionTextProperty()->SetFontSize(13);
      cap->GetCaptionTextProperty()->ShadowOff();
    }
    impl_->renderer->AddActor(axes);
  }
  axes->SetTotalLength(length_mm, length_mm, length_mm);
  vtkNew<vtkMatrix4x4> m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, T_world_frame.matrix()(r, c));
  vtkNew<vtkTransform> t;
  t->SetMatrix(m);
  axes->SetUserTransform(t);
}

void SceneView::SetLines(const std::string& name, const Lines& lines) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> cells;
  for (const auto& poly : lines.polylines) {
    if (poly.size() < 2) continue;
    cells->InsertNextCell(static_cast<vtkIdType>(poly.size()));
    for (const auto& p : poly) cells->InsertCellPoint(points->InsertNextPoint(p.x(), p.y(), p.z()));
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetLines(cells);
  auto& actor = impl_->lines[name];
  if (!actor) {
    actor = vtkSmartPointer<vtkActor>::New();
    vtkNew<vtkPolyDataMapper> mapper;
    actor->SetMapper(mapper);
    actor->GetProperty()->LightingOff();
    impl_->renderer->AddActor(actor);
  }
  vtkPolyDataMapper::SafeDownCast(actor->GetMapper())->SetInputData(data);
  actor->GetProperty()->SetColor(lines.rgb.x(), lines.rgb.y(), lines.rgb.z());
  actor->GetProperty()->SetLineWidth(static_cast<float>(lines.width_px));
}

void SceneView::RemoveFrame(const std::string& frame) {
  auto it = impl_->frames.find(frame);
  if (it == impl_->frames.end()) return;
  impl_->renderer->RemoveActor(it->second);
  impl_->frames.erase(it);
}

bool SceneView::HasFrame(const std::string& frame) const { return impl_->frames.count(frame) > 0; }

void SceneView::ResetCamera() {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  cam->SetFocalPoint(1200, 0, 500);
  cam->SetPosition(-2200, -2600, 2600);
  cam->SetViewUp(0, 0, 1);
  impl_->renderer->ResetCameraClippingRange();
}

void SceneView::LookAt(const Eigen::Vector3d& c, double distance) {
  vtkCamera* cam = impl_->renderer->GetActiveCamera();
  const Eigen::Vector3d dir = Eigen::Vector3d(-0.55, -0.65, 0.52).normalized();
  const Eigen::Vector3d eye = c + distance * dir;
  cam->SetFocalPoint(c.x(), c.y(), c.z());
  cam->SetPosition(eye.x(), eye.y(), eye.z());
  cam->SetViewUp(0, 0, 1);
  impl_->renderer->ResetCameraClippingRange();
}

void SceneView::Render() { impl_->window->Render(); }

int SceneView::frame_count() const { return static_cast<int>(impl_->frames.size()); }

}  // namespace vgrasp::ui
