#include "widgets/point_cloud_view.h"

#include <QEvent>
#include <QMouseEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>
#include <vtkCamera.h>
#include <vtkCameraPass.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkImageData.h>
#include <vtkLightsPass.h>
#include <vtkOpaquePass.h>
#include <vtkOverlayPass.h>
#include <vtkPoints.h>
#include <vtkRenderPassCollection.h>
#include <vtkSequencePass.h>
#include <vtkTextProperty.h>
#include <vtkTranslucentPass.h>
#include <vtkWindowToImageFilter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "widgets/view_layers.h"

namespace hoi {

namespace {
constexpr std::chrono::milliseconds kScrubGap{250};
}  // namespace

// The view's window and renderer, and its layers (widgets/view_layers.h), each owning its VTK pipeline.
struct PointCloudView::Impl {
  QVTKOpenGLStereoWidget* widget = nullptr;  // a native window: the rest of the main window stays raster-painted
  vtkNew<vtkGenericOpenGLRenderWindow> window;
  vtkNew<vtkRenderer> renderer;
  vtkNew<vtkTextActor> caption;
  bool camera_placed = false;
  CloudLayer cloud{renderer};
  HandSurfaceLayer hand{renderer};
  ObjectSurfaceLayer object{renderer};
  DeformationGraphLayer deformation_graph{renderer, object.displacementColours()};
  FingertipLayer tips{renderer};
  PhysicsLayer physics{renderer};
  PhysicsOverlay overlay;
  PhysicsLayers layers;
  double force_scale_m_per_n = 0.02;
  // Level of detail: a still frame shows up to point_budget points, multisampled (anti-aliased);
  // while frames follow each other within kScrubGap (scrubbing, playing) the cloud is drawn with
  // interactive_point_budget and without multisampling, and in full detail once the frames stop.
  // In software OpenGL (llvmpipe) 4x multisampling more than doubles the draw time of the view,
  // order-independent translucency costs about 3 ms and 8000 points about 2 ms.
  int point_budget = 40000;
  int interactive_point_budget = 10000;
  bool reduced = false;
  int still_multisamples = 0;
  QTimer* still_timer = nullptr;
  vtkNew<vtkCameraPass> scrub_pass;  // lights, opaque, translucent (plain blending), overlay
  void setReduced(bool on);
  std::chrono::steady_clock::time_point last_cloud_time{};
  std::shared_ptr<const DepthPointCloud> cloud_source;  // the last cloud and its labels, for the redraw
  PointLabeller labeller;                               // at full detail
  double near_m = 0.0, far_m = 1.0;
  QPoint press_position;
  void fillCloud(int budget) {
    if (cloud_source) cloud.fill(*cloud_source, budget, labeller, near_m, far_m);
  }
  void rebuildPhysics() { physics.show(physicsGeometry(overlay, layers, force_scale_m_per_n)); }
};

PointCloudView::PointCloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLStereoWidget(this);
  impl_->widget->setRenderWindow(impl_->window);
  layout->addWidget(impl_->widget);
  impl_->window->AddRenderer(impl_->renderer);
  impl_->renderer->SetBackground(0.12, 0.12, 0.14);
  impl_->widget->embeddedOpenGLWindow()->installEventFilter(this);  // mouse events go to the native window
  impl_->still_timer = new QTimer(this);
  impl_->still_timer->setSingleShot(true);
  impl_->still_timer->setInterval(kScrubGap);
  connect(impl_->still_timer, &QTimer::timeout, this, [this] { showFullDetail(); });
  impl_->still_multisamples = impl_->window->GetMultiSamples();
  {
    vtkNew<vtkLightsPass> lights;
    vtkNew<vtkOpaquePass> opaque;
    vtkNew<vtkTranslucentPass> translucent;
    vtkNew<vtkOverlayPass> overlay;
    vtkNew<vtkRenderPassCollection> passes;
    passes->AddItem(lights);
    passes->AddItem(opaque);
    passes->AddItem(translucent);
    passes->AddItem(overlay);
    vtkNew<vtkSequencePass> sequence;
    sequence->SetPasses(passes);
    impl_->scrub_pass->SetDelegatePass(sequence);
  }
  clearOverlays();

  impl_->caption->SetInput("3D: depth point cloud");
  impl_->caption->GetTextProperty()->SetFontSize(14);
  impl_->caption->SetDisplayPosition(8, 8);
  impl_->renderer->AddViewProp(impl_->caption);
}

PointCloudView::~PointCloudView() = default;

void PointCloudView::setPointBudget(int max_points, int while_scrubbing) {
  impl_->point_budget = std::max(0, max_points);
  impl_->interactive_point_budget = std::max(0, while_scrubbing);
}

bool PointCloudView::showsReducedDetail() const { return impl_->reduced; }

void PointCloudView::showFullDetail() {
  Impl& d = *impl_;
  d.still_timer->stop();
  if (!d.reduced) return;
  d.setReduced(false);
  d.fillCloud(d.point_budget);
  d.widget->update();
}

void PointCloudView::Impl::setReduced(bool on) {
  if (on == reduced) return;
  reduced = on;
  window->SetMultiSamples(on ? 0 : still_multisamples);
  // Translucent layers (hand, object) blended in drawing order while scrubbing; VTK's order-independent
  // translucency (float buffers and a compositing pass) for still frames.
  renderer->SetPass(on ? scrub_pass.Get() : nullptr);
}

void PointCloudView::setCloud(std::shared_ptr<const DepthPointCloud> cloud, double near_m, double far_m,
                              PointLabeller labeller) {
  Impl& d = *impl_;
  if (!cloud) cloud = std::make_shared<const DepthPointCloud>();
  d.cloud_source = std::move(cloud);
  d.labeller = std::move(labeller);
  d.near_m = near_m;
  d.far_m = far_m;
  const auto now = std::chrono::steady_clock::now();
  const bool scrubbing = now - d.last_cloud_time < kScrubGap;
  d.last_cloud_time = now;
  if (scrubbing && d.interactive_point_budget > 0) {
    d.setReduced(true);
    d.fillCloud(d.interactive_point_budget);
    d.still_timer->start();  // the full detail when the frames stop
  } else {
    d.still_timer->stop();
    d.setReduced(false);
    d.fillCloud(d.point_budget);
  }
  if (!d.camera_placed && d.cloud_source->size() > 0) resetCamera();
  d.widget->update();
}

void PointCloudView::setHandSurface(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals) {
  impl_->hand.setMesh(mesh, normals);
}

void PointCloudView::setObjectSurface(const TriangleMesh& mesh, const Eigen::Isometry3d& pose,
                                      const DeformationGraph* deformation) {
  impl_->object.setMesh(mesh, pose, deformation);
  impl_->deformation_graph.setGraph(mesh.empty() ? nullptr : deformation, pose);
}

void PointCloudView::setDeformationLayers(const DeformationLayers& layers) {
  impl_->object.setColoured(layers.colours);
  impl_->deformation_graph.setVisible(layers.graph);
}

DeformationLayers PointCloudView::deformationLayers() const {
  return {impl_->deformation_graph.visible(), impl_->object.coloured()};
}
int PointCloudView::deformationNodeCount() const { return impl_->deformation_graph.nodeCount(); }
int PointCloudView::deformationEdgeCount() const { return impl_->deformation_graph.edgeCount(); }
double PointCloudView::shownDeformationMm() const { return impl_->object.largestDisplacementMm(); }

void PointCloudView::setFingertips(const std::vector<Eigen::Vector3d>& tips) { impl_->tips.setTips(tips); }

void PointCloudView::clearOverlays() {
  setHandSurface(TriangleMesh(), {});
  setObjectSurface(TriangleMesh(), Eigen::Isometry3d::Identity());
  setFingertips({});
  setPhysicsOverlay(PhysicsOverlay());
}

void PointCloudView::setPhysicsOverlay(const PhysicsOverlay& overlay) {
  impl_->overlay = overlay;
  impl_->rebuildPhysics();
}

void PointCloudView::setPhysicsLayers(const PhysicsLayers& layers) {
  impl_->layers = layers;
  impl_->rebuildPhysics();
  impl_->widget->update();
}

const PhysicsLayers& PointCloudView::physicsLayers() const { return impl_->layers; }
const PhysicsOverlay& PointCloudView::physicsOverlay() const { return impl_->overlay; }

void PointCloudView::setForceScale(double metres_per_newton) {
  impl_->force_scale_m_per_n = metres_per_newton;
  impl_->rebuildPhysics();
}

int PointCloudView::physicsLineCount() const { return static_cast<int>(impl_->physics.lineCount()); }

QWindow* PointCloudView::viewWindow() const { return impl_->widget->embeddedOpenGLWindow(); }

QPointF PointCloudView::projectToWidget(const Eigen::Vector3d& world) const {
  // VTK's display coordinates are device pixels with y up.
  const double ratio = impl_->widget->devicePixelRatioF();
  impl_->renderer->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
  impl_->renderer->WorldToDisplay();
  const double* d = impl_->renderer->GetDisplayPoint();
  return QPointF(d[0] / ratio, impl_->widget->height() - d[1] / ratio);
}

int PointCloudView::pickContact(const QPoint& at) const {
  // The drawn contact point (or final tip) nearest to the click, within 20 px.
  int best = -1;
  double best_distance = 20.0;
  for (const ContactOverlay& c : impl_->overlay.contacts) {
    if (c.finger < 0 || c.finger >= 5 || !impl_->layers.fingers[c.finger]) continue;
    for (const Eigen::Vector3d& p : {c.surface_point, c.tip_after}) {
      const QPointF shown = projectToWidget(p);
      const double distance = std::hypot(shown.x() - at.x(), shown.y() - at.y());
      if (distance < best_distance) {
        best_distance = distance;
        best = c.finger;
      }
    }
  }
  return best;
}

bool PointCloudView::eventFilter(QObject* watched, QEvent* event) {
  const QObject* view_window = impl_->widget->embeddedOpenGLWindow();
  if (watched == view_window && event->type() == QEvent::MouseButtonPress)
    impl_->press_position = static_cast<QMouseEvent*>(event)->pos();
  if (watched == view_window && event->type() == QEvent::MouseButtonRelease) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    // A click (not an orbit drag) picks a contact.
    if (mouse->button() == Qt::LeftButton && (mouse->pos() - impl_->press_position).manhattanLength() < 4) {
      const int finger = pickContact(mouse->pos());
      if (finger >= 0) emit contactPicked(finger);
    }
  }
  return QWidget::eventFilter(watched, event);
}

void PointCloudView::resetCamera(double azimuth_deg) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  // The sensor frame: x right, y down, z forward.
  camera->SetViewUp(0, -1, 0);
  camera->SetViewAngle(50.0);
  vtkPoints* points = impl_->cloud.points();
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

void PointCloudView::focusOn(const Eigen::Vector3d& point, double distance_m, double azimuth_deg) {
  vtkCamera* camera = impl_->renderer->GetActiveCamera();
  camera->SetViewUp(0, -1, 0);
  camera->SetFocalPoint(point.x(), point.y(), point.z());
  camera->SetPosition(point.x(), point.y(), point.z() - distance_m);
  camera->Azimuth(azimuth_deg);
  camera->Elevation(-15.0);
  camera->OrthogonalizeViewUp();
  impl_->camera_placed = true;
  impl_->renderer->ResetCameraClippingRange();
  impl_->widget->update();
}

std::vector<double> PointCloudView::cameraState() const {
  vtkCamera* c = impl_->renderer->GetActiveCamera();
  std::vector<double> s(9);
  c->GetPosition(&s[0]);
  c->GetFocalPoint(&s[3]);
  c->GetViewUp(&s[6]);
  return s;
}

void PointCloudView::setCameraState(const std::vector<double>& s) {
  if (s.size() != 9) return;
  vtkCamera* c = impl_->renderer->GetActiveCamera();
  c->SetPosition(s[0], s[1], s[2]);
  c->SetFocalPoint(s[3], s[4], s[5]);
  c->SetViewUp(s[6], s[7], s[8]);
  impl_->camera_placed = true;
  impl_->renderer->ResetCameraClippingRange();
  impl_->widget->update();
}

QImage PointCloudView::renderToImage() {
  showFullDetail();
  // Read from VTK's own framebuffer right after its render (the window's buffer after a swap holds
  // nothing reliable).
  vtkNew<vtkWindowToImageFilter> reader;
  reader->SetInput(impl_->window);
  reader->SetInputBufferTypeToRGB();
  reader->ReadFrontBufferOff();
  reader->ShouldRerenderOn();
  reader->Update();
  vtkImageData* pixels = reader->GetOutput();
  int dims[3] = {0, 0, 0};
  pixels->GetDimensions(dims);
  if (dims[0] <= 0 || dims[1] <= 0 || pixels->GetNumberOfScalarComponents() != 3) return {};
  QImage image(dims[0], dims[1], QImage::Format_RGB888);
  const auto* rgb = static_cast<const unsigned char*>(pixels->GetScalarPointer());
  for (int y = 0; y < dims[1]; ++y)  // VTK's rows go up
    std::memcpy(image.scanLine(dims[1] - 1 - y), rgb + static_cast<size_t>(y) * dims[0] * 3, static_cast<size_t>(dims[0]) * 3);
  return image;
}

void PointCloudView::resetCameraOnNextCloud() { impl_->camera_placed = false; }

void PointCloudView::renderNow() { impl_->window->Render(); }

int PointCloudView::displayedPointCount() const {
  return impl_->cloud.pointCount();
}

}  // namespace hoi
