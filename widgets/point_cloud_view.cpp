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
#include <vtkFloatArray.h>
#include <vtkGlyph3D.h>
#include <vtkSphereSource.h>
#include <vtkTransform.h>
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
  // Overlays.
  vtkNew<vtkPolyData> hand;
  vtkNew<vtkActor> hand_actor;
  vtkNew<vtkPolyData> object;
  vtkNew<vtkActor> object_actor;
  vtkNew<vtkPolyData> tips;
  vtkNew<vtkGlyph3D> tip_glyphs;
  vtkNew<vtkActor> tip_actor;
};

namespace {
// Triangle mesh -> vtkPolyData (optionally with point normals).
void fillPolyData(vtkPolyData* out, const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>* normals,
                  const Eigen::Isometry3d& pose) {
  vtkNew<vtkPoints> points;
  points->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = pose * mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
  }
  vtkNew<vtkCellArray> triangles;
  for (const auto& f : mesh.faces) {
    const vtkIdType ids[3] = {f[0], f[1], f[2]};
    triangles->InsertNextCell(3, ids);
  }
  out->SetPoints(points);
  out->SetPolys(triangles);
  if (normals && normals->size() == mesh.vertices.size()) {
    vtkNew<vtkFloatArray> n;
    n->SetNumberOfComponents(3);
    n->SetNumberOfTuples(static_cast<vtkIdType>(normals->size()));
    for (size_t i = 0; i < normals->size(); ++i) {
      const Eigen::Vector3d v = pose.linear() * (*normals)[i];
      n->SetTuple3(static_cast<vtkIdType>(i), v.x(), v.y(), v.z());
    }
    out->GetPointData()->SetNormals(n);
  } else {
    out->GetPointData()->SetNormals(nullptr);
  }
  out->Modified();
}

const double kFingerColours[5][3] = {{0.95, 0.30, 0.30}, {0.95, 0.75, 0.20}, {0.35, 0.85, 0.35},
                                     {0.30, 0.65, 0.95}, {0.75, 0.40, 0.95}};
}  // namespace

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
  // Overlay layers: hand sphere-mesh (skin, translucent), object (blue), fingertip markers.
  vtkNew<vtkPolyDataMapper> hand_mapper;
  hand_mapper->SetInputData(impl_->hand);
  impl_->hand_actor->SetMapper(hand_mapper);
  impl_->hand_actor->GetProperty()->SetColor(0.93, 0.72, 0.60);
  impl_->hand_actor->GetProperty()->SetOpacity(0.55);
  impl_->renderer->AddActor(impl_->hand_actor);
  vtkNew<vtkPolyDataMapper> object_mapper;
  object_mapper->SetInputData(impl_->object);
  impl_->object_actor->SetMapper(object_mapper);
  impl_->object_actor->GetProperty()->SetColor(0.25, 0.50, 0.90);
  impl_->object_actor->GetProperty()->SetOpacity(0.45);
  impl_->renderer->AddActor(impl_->object_actor);
  vtkNew<vtkSphereSource> marker;
  marker->SetRadius(0.004);
  marker->SetThetaResolution(12);
  marker->SetPhiResolution(12);
  impl_->tip_glyphs->SetSourceConnection(marker->GetOutputPort());
  impl_->tip_glyphs->SetInputData(impl_->tips);
  impl_->tip_glyphs->SetColorModeToColorByScalar();
  impl_->tip_glyphs->SetScaleModeToDataScalingOff();
  vtkNew<vtkPolyDataMapper> tip_mapper;
  tip_mapper->SetInputConnection(impl_->tip_glyphs->GetOutputPort());
  tip_mapper->SetScalarModeToUsePointData();
  impl_->tip_actor->SetMapper(tip_mapper);
  impl_->renderer->AddActor(impl_->tip_actor);
  clearOverlays();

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

void PointCloudView::setHandSurface(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals) {
  fillPolyData(impl_->hand, mesh, &normals, Eigen::Isometry3d::Identity());
  impl_->hand_actor->SetVisibility(!mesh.empty());
}

void PointCloudView::setObjectSurface(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  fillPolyData(impl_->object, mesh, nullptr, pose);
  impl_->object_actor->SetVisibility(!mesh.empty());
}

void PointCloudView::setFingertips(const std::vector<Eigen::Vector3d>& tips) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("finger");
  for (size_t i = 0; i < tips.size(); ++i) {
    points->InsertNextPoint(tips[i].x(), tips[i].y(), tips[i].z());
    const double* c = kFingerColours[i % 5];
    colours->InsertNextTuple3(255 * c[0], 255 * c[1], 255 * c[2]);
  }
  impl_->tips->SetPoints(points);
  impl_->tips->GetPointData()->SetScalars(colours);
  impl_->tips->Modified();
  impl_->tip_actor->SetVisibility(!tips.empty());
}

void PointCloudView::clearOverlays() {
  setHandSurface(TriangleMesh(), {});
  setObjectSurface(TriangleMesh(), Eigen::Isometry3d::Identity());
  setFingertips({});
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
