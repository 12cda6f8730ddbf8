#include "widgets/point_cloud_view.h"

#include <QVBoxLayout>
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

namespace hoi {

struct PointCloudView::Impl {
  QVTKOpenGLNativeWidget* widget = nullptr;
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkPolyData> cloud;
  vtkNew<vtkPolyDataMapper> mapper;
  vtkNew<vtkActor> actor;
  vtkNew<vtkTextActor> caption;
  bool camera_placed = false;
};

PointCloudView::PointCloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLNativeWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  layout->addWidget(impl_->widget);

  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.12, 0.12, 0.14);
  impl_->mapper->SetInputData(impl_->cloud);
  impl_->mapper->SetScalarModeToUsePointData();
  impl_->actor->SetMapper(impl_->mapper);
  impl_->actor->GetProperty()->SetPointSize(2.0);
  impl_->renderer->AddActor(impl_->actor);
  impl_->caption->SetInput("3D: depth point cloud");
  impl_->caption->GetTextProperty()->SetFontSize(14);
  impl_->caption->SetDisplayPosition(8, 8);
  impl_->renderer->AddViewProp(impl_->caption);
}

PointCloudView::~PointCloudView() = default;

void PointCloudView::setCloud(const DepthPointCloud& cloud, double near_m, double far_m) {
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(cloud.size()));
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("colour");
  colours->SetNumberOfTuples(static_cast<vtkIdType>(cloud.size()));
  vtkNew<vtkCellArray> vertices;
  const double span = std::max(1e-6, far_m - near_m);
  for (size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
    // Shade by depth (near bright) and by normal facing for a sense of shape.
    const double nearness = std::clamp((far_m - p.z()) / span, 0.0, 1.0);
    const Eigen::Vector3f& n = cloud.normals[i];
    const double facing = n.squaredNorm() > 0 ? std::abs(n.z()) : 0.6;
    const double light = 0.35 + 0.65 * facing;
    colours->SetTuple3(static_cast<vtkIdType>(i), 255 * light * (0.3 + 0.7 * nearness),
                       255 * light * (0.45 + 0.3 * nearness), 255 * light * (1.0 - 0.6 * nearness));
  }
  vertices->AllocateExact(1, static_cast<vtkIdType>(cloud.size()));
  vertices->InsertNextCell(static_cast<vtkIdType>(cloud.size()));
  for (size_t i = 0; i < cloud.size(); ++i) vertices->InsertCellPoint(static_cast<vtkIdType>(i));
  impl_->cloud->SetPoints(points);
  impl_->cloud->SetVerts(vertices);
  impl_->cloud->GetPointData()->SetScalars(colours);
  impl_->cloud->Modified();
  if (!impl_->camera_placed && cloud.size() > 0) resetCamera();
  impl_->widget->update();
}

void PointCloudView::resetCamera(double azimuth_deg) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  // The sensor frame: x right, y down, z forward.
  camera->SetViewUp(0, -1, 0);
  camera->SetViewAngle(50.0);
  vtkPoints* points = impl_->cloud->GetPoints();
  const vtkIdType count = points ? points->GetNumberOfPoints() : 0;
  if (count == 0) {
    camera->SetPosition(0, 0, 0);
    camera->SetFocalPoint(0, 0, 1);
    return;
  }
  // Orbit about the foreground: the centroid of the points within 25 cm of the nearest one,
  // which is where a hand and the object it holds are.
  double nearest = 1e9;
  for (vtkIdType i = 0; i < count; ++i) nearest = std::min(nearest, points->GetPoint(i)[2]);
  double focus[3] = {0, 0, 0};
  int used = 0;
  for (vtkIdType i = 0; i < count; ++i) {
    const double* p = points->GetPoint(i);
    if (p[2] > nearest + 0.25) continue;
    for (int a = 0; a < 3; ++a) focus[a] += p[a];
    ++used;
  }
  for (double& f : focus) f /= used;
  camera->SetFocalPoint(focus);
  camera->SetPosition(focus[0], focus[1], focus[2] - 0.5);
  camera->Azimuth(azimuth_deg);
  camera->Elevation(-12.0);
  camera->OrthogonalizeViewUp();
  impl_->camera_placed = true;
  impl_->renderer->ResetCameraClippingRange();
}

void PointCloudView::resetCameraOnNextCloud() { impl_->camera_placed = false; }

void PointCloudView::renderNow() { impl_->window->Render(); }

int PointCloudView::displayedPointCount() const {
  return static_cast<int>(impl_->cloud->GetNumberOfPoints());
}

}  // namespace hoi
