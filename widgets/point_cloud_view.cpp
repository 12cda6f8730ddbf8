#include "widgets/point_cloud_view.h"

#include <QVBoxLayout>
#include <QTimer>
#include <QVTKOpenGLStereoWidget.h>
#include <QVTKOpenGLWindow.h>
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
#include <vtkMatrix4x4.h>
#include <vtkSmartPointer.h>
#include <vtkCameraPass.h>
#include <vtkImageData.h>
#include <vtkLightsPass.h>
#include <vtkOpaquePass.h>
#include <vtkOverlayPass.h>
#include <vtkRenderPassCollection.h>
#include <vtkSequencePass.h>
#include <vtkTranslucentPass.h>
#include <vtkQuadricClustering.h>
#include <vtkTransform.h>
#include <vtkWindowToImageFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkCellData.h>
#include <vtkRendererCollection.h>
#include <vtkCallbackCommand.h>
#include <QEvent>
#include <QMouseEvent>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

namespace hoi {

namespace {
constexpr std::chrono::milliseconds kScrubGap{250};
constexpr size_t kMaxDrawnObjectTriangles = 20000;
}  // namespace

struct PointCloudView::Impl {
  QVTKOpenGLStereoWidget* widget = nullptr;  // a native window: the rest of the main window stays raster-painted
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
  std::array<double, 8> object_fingerprint{};  // sizes, first and last vertex of the mesh `object` holds
  vtkNew<vtkPolyData> tips;
  vtkNew<vtkGlyph3D> tip_glyphs;
  vtkNew<vtkActor> tip_actor;
  // Physics overlay: lines (cones, forces, distances, dynamics) with per-cell colours, and labels.
  vtkNew<vtkPolyData> physics_lines;
  vtkNew<vtkActor> physics_actor;
  vtkNew<vtkPolyData> physics_points;  // arrow heads and the centre of mass
  vtkNew<vtkGlyph3D> physics_glyphs;
  vtkNew<vtkActor> physics_points_actor;
  // 2D text drawn in the overlay, over the scene; placed at its anchor's projection before each render.
  std::array<vtkNew<vtkTextActor>, 5> labels;
  std::array<Eigen::Vector3d, 5> label_anchors;  // world points the labels belong to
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
  vtkNew<vtkCallbackCommand> label_layout;  // before each render: the labels' rows (layoutLabels)
  void rebuildPhysics();
  void fillCloud(int budget);
  void layoutLabels();
};

namespace {
// Anchors behind the camera project far off the screen (or to inf and NaN).
bool labelAnchorOnScreen(const QPointF& px) { return std::abs(px.x()) < 1e5 && std::abs(px.y()) < 1e5; }
}  // namespace

double labelCentreInView(double anchor_x, double width_px, double view_width_px) {
  const double half = 0.5 * width_px + 4.0;
  if (2.0 * half >= view_width_px) return 0.5 * view_width_px;
  return std::clamp(anchor_x, half, view_width_px - half);
}

std::vector<double> stackedLabelOffsets(const std::vector<QPointF>& anchors_px, const std::vector<double>& widths_px,
                                        double row_px) {
  struct Placed {
    double x0, x1, y;
  };
  // Off-screen anchors keep their place and take no part: far out y + row_px can equal y, and NaN
  // cannot be sorted.
  std::vector<size_t> order;
  for (size_t k = 0; k < anchors_px.size(); ++k)
    if (labelAnchorOnScreen(anchors_px[k]) && std::isfinite(widths_px[k]))
      order.push_back(k);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return anchors_px[a].y() < anchors_px[b].y(); });
  std::vector<double> offsets(anchors_px.size(), 0.0);
  std::vector<Placed> placed;
  for (size_t k : order) {
    const double half = 0.5 * widths_px[k];
    Placed box{anchors_px[k].x() - half, anchors_px[k].x() + half, anchors_px[k].y()};
    // Each move goes above one more placed label, so placed.size() moves are enough.
    for (size_t moves = 0; moves <= placed.size(); ++moves) {
      bool moved = false;
      for (const Placed& other : placed)
        if (box.x0 < other.x1 && other.x0 < box.x1 && std::abs(box.y - other.y) < row_px) {
          box.y = other.y + row_px;
          moved = true;
        }
      if (!moved) break;
    }
    placed.push_back(box);
    offsets[k] = box.y - anchors_px[k].y();
  }
  return offsets;
}

// Neighbouring fingers' contacts lie 2 cm apart, and their labels are wider than that on screen.
// Before each render (the camera may have moved) the labels are stacked in rows.
void PointCloudView::Impl::layoutLabels() {
  constexpr double kRowPx = 18.0, kCharPx = 7.5;  // font size 13
  std::vector<QPointF> anchors;
  std::vector<double> widths;
  std::vector<int> fingers;
  for (int f = 0; f < static_cast<int>(labels.size()); ++f) {
    if (!labels[f]->GetVisibility()) continue;
    double display[3];
    const Eigen::Vector3d& world = label_anchors[f];
    renderer->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
    renderer->WorldToDisplay();
    renderer->GetDisplayPoint(display);
    const double width = kCharPx * static_cast<double>(std::strlen(labels[f]->GetInput() ? labels[f]->GetInput() : ""));
    // A contact near the view's edge keeps its label inside the view (the rows below see it there).
    if (labelAnchorOnScreen(QPointF(display[0], display[1])))
      display[0] = labelCentreInView(display[0], width, renderer->GetSize()[0]);
    anchors.emplace_back(display[0], display[1]);
    widths.push_back(width);
    fingers.push_back(f);
  }
  const std::vector<double> offsets = stackedLabelOffsets(anchors, widths, kRowPx);
  for (size_t k = 0; k < fingers.size(); ++k) {
    if (labelAnchorOnScreen(anchors[k]))
      labels[fingers[k]]->SetDisplayPosition(static_cast<int>(std::lround(anchors[k].x())),
                                             static_cast<int>(std::lround(anchors[k].y() + offsets[k])));
    else
      labels[fingers[k]]->SetDisplayPosition(-10000, -10000);  // behind the camera: off the screen
  }
}

namespace {
// True when `data` holds the vertex count and the triangles of `mesh` (sizes and the first triangle:
// the hand's tessellation keeps its topology from frame to frame).
bool holdsTriangles(vtkPolyData* data, const TriangleMesh& mesh) {
  vtkCellArray* polys = data->GetPolys();
  const auto faces = static_cast<vtkIdType>(mesh.faces.size());
  if (!data->GetPoints() || data->GetPoints()->GetNumberOfPoints() != static_cast<vtkIdType>(mesh.vertices.size()) ||
      !polys || faces == 0 || polys->GetNumberOfCells() != faces || polys->GetNumberOfConnectivityIds() != 3 * faces)
    return false;
  vtkIdType n = 0;
  const vtkIdType* ids = nullptr;
  polys->GetCellAtId(0, n, ids);
  return n == 3 && ids[0] == mesh.faces[0][0] && ids[1] == mesh.faces[0][1] && ids[2] == mesh.faces[0][2];
}

// Triangle mesh -> vtkPolyData (optionally with point normals). A mesh with the faces already held
// (the hand from frame to frame) only moves its points: the triangles, and with them VTK's index
// buffer, stay.
void fillPolyData(vtkPolyData* out, const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>* normals,
                  const Eigen::Isometry3d& pose) {
  vtkPoints* points = out->GetPoints();
  if (!holdsTriangles(out, mesh)) {
    vtkNew<vtkPoints> fresh;
    fresh->SetDataTypeToFloat();
    fresh->SetNumberOfPoints(static_cast<vtkIdType>(mesh.vertices.size()));
    out->SetPoints(fresh);
    points = fresh;
    vtkNew<vtkCellArray> triangles;
    triangles->AllocateExact(static_cast<vtkIdType>(mesh.faces.size()), 3 * static_cast<vtkIdType>(mesh.faces.size()));
    for (const auto& f : mesh.faces) {
      const vtkIdType ids[3] = {f[0], f[1], f[2]};
      triangles->InsertNextCell(3, ids);
    }
    out->SetPolys(triangles);
  }
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d p = pose * mesh.vertices[i];
    points->SetPoint(static_cast<vtkIdType>(i), p.x(), p.y(), p.z());
  }
  points->Modified();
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

vtkSmartPointer<vtkMatrix4x4> vtkMatrixOf(const Eigen::Isometry3d& pose) {
  auto matrix = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) matrix->SetElement(r, c, pose.matrix()(r, c));
  return matrix;
}

const double kFingerColours[5][3] = {{0.95, 0.30, 0.30}, {0.95, 0.75, 0.20}, {0.35, 0.85, 0.35},
                                     {0.30, 0.65, 0.95}, {0.75, 0.40, 0.95}};
}  // namespace

namespace {

struct LineBuilder {
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  LineBuilder() {
    colours->SetNumberOfComponents(4);
    colours->SetName("colour");
  }
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const std::array<double, 4>& rgba) {
    const vtkIdType ia = points->InsertNextPoint(a.data()), ib = points->InsertNextPoint(b.data());
    const vtkIdType ids[2] = {ia, ib};
    lines->InsertNextCell(2, ids);
    colours->InsertNextTuple4(255 * rgba[0], 255 * rgba[1], 255 * rgba[2], 255 * rgba[3]);
  }
};

// Any unit vector orthogonal to n.
Eigen::Vector3d orthogonal(const Eigen::Vector3d& n) {
  const Eigen::Vector3d a = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(a).normalized();
}

// Green well inside the cone, through yellow, to red on (or beyond) its boundary.
std::array<double, 4> marginColour(double margin, double mu) {
  const double s = std::clamp(margin / std::max(1e-6, std::atan(mu)), 0.0, 1.0);  // margin in radians
  return {1.0 - s, 0.35 + 0.6 * s, 0.15, 1.0};
}

}  // namespace

void PointCloudView::Impl::rebuildPhysics() {
  LineBuilder lines;
  vtkNew<vtkPoints> heads;
  vtkNew<vtkUnsignedCharArray> head_colours;
  head_colours->SetNumberOfComponents(3);
  head_colours->SetName("colour");
  const auto head = [&](const Eigen::Vector3d& at, const std::array<double, 4>& c) {
    heads->InsertNextPoint(at.data());
    head_colours->InsertNextTuple3(255 * c[0], 255 * c[1], 255 * c[2]);
  };
  const double s = force_scale_m_per_n;
  for (auto& label : labels) label->SetVisibility(false);
  // The four-edge cone of the forces a contact may apply (apex at p_i, axis along the outward
  // normal, the pusher's side, radius mu x height) and the force on the object, ending at p_i.
  const auto coneAndForce = [&](const ContactOverlay& c, const std::array<double, 4>& colour) {
    if (layers.cones && c.outward_normal.norm() > 0.5) {
      const double h = 0.015;
      const Eigen::Vector3d n = c.outward_normal.normalized(), t1 = orthogonal(n), t2 = n.cross(t1);
      const Eigen::Vector3d centre = c.surface_point + h * n;
      const double r = overlay.friction_mu * h;
      const Eigen::Vector3d rim[4] = {centre + r * t1, centre + r * t2, centre - r * t1, centre - r * t2};
      for (int e = 0; e < 4; ++e) {
        lines.add(c.surface_point, rim[e], colour);
        lines.add(rim[e], rim[(e + 1) % 4], colour);
      }
    }
    if (layers.forces && c.force_n.norm() > 1e-6) {
      const std::array<double, 4> margin = marginColour(c.cone_margin, overlay.friction_mu);
      lines.add(c.surface_point - s * c.force_n, c.surface_point, margin);
      head(c.surface_point, margin);
    }
  };
  for (const ContactOverlay& c : overlay.supports) coneAndForce(c, {0.75, 0.6, 0.4, 1.0});  // the table's colour
  for (const ContactOverlay& c : overlay.contacts) {
    if (c.finger < 0 || c.finger >= 5 || !layers.fingers[c.finger]) continue;
    const double* fc = kFingerColours[c.finger];
    const std::array<double, 4> finger{fc[0], fc[1], fc[2], 1.0};
    if (layers.distances) {
      lines.add(c.tip_before, c.surface_point, {0.6, 0.6, 0.6, 1.0});    // d_i (kinematic)
      lines.add(c.tip_after, c.surface_point, {1.0, 1.0, 1.0, 1.0});     // after the IK
      head(c.tip_before, {0.6, 0.6, 0.6, 1.0});
    }
    if (!c.candidate) continue;
    coneAndForce(c, finger);
    if (layers.labels) {
      auto& label = labels[c.finger];
      char text[160];
      std::snprintf(text, sizeof text, "%s F_N %.2f N  d %.1f -> %.1f mm  C %.2f", c.slide_branch.c_str(),
                    c.normal_force_n, 1000 * c.distance_before_m, 1000 * c.final_distance_m, c.confidence);
      label->SetInput(text);
      label_anchors[c.finger] = c.surface_point + 0.02 * c.outward_normal;
      label->GetTextProperty()->SetColor(fc[0], fc[1], fc[2]);
      label->SetVisibility(true);
    }
  }
  if (layers.ghost)
    for (const auto& [point, force] : overlay.ghost_forces) lines.add(point - s * force, point, {0.5, 0.5, 0.7, 1.0});
  if (layers.dynamics && overlay.has_dynamics) {
    const Eigen::Vector3d& c = overlay.centre_of_mass;
    head(c, {1.0, 1.0, 1.0, 1.0});
    lines.add(c, c + s * overlay.gravity_force_n, {0.95, 0.85, 0.2, 1.0});
    if (overlay.residual_force_n.norm() > 1e-6) lines.add(c, c + s * overlay.residual_force_n, {0.95, 0.3, 0.9, 1.0});
    if (overlay.residual_torque_nm.norm() > 1e-9)
      lines.add(c, c + 10.0 * s * overlay.residual_torque_nm, {0.3, 0.9, 0.95, 1.0});  // N m -> 10x for visibility
  }
  physics_lines->SetPoints(lines.points);
  physics_lines->SetLines(lines.lines);
  physics_lines->GetCellData()->SetScalars(lines.colours);
  physics_lines->Modified();
  physics_actor->SetVisibility(lines.lines->GetNumberOfCells() > 0);
  physics_points->SetPoints(heads);
  physics_points->GetPointData()->SetScalars(head_colours);
  physics_points->Modified();
  physics_points_actor->SetVisibility(heads->GetNumberOfPoints() > 0);
}

PointCloudView::PointCloudView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->widget = new QVTKOpenGLStereoWidget(this);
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
  vtkNew<vtkPolyDataMapper> physics_mapper;
  physics_mapper->SetInputData(impl_->physics_lines);
  physics_mapper->SetScalarModeToUseCellData();
  impl_->physics_actor->SetMapper(physics_mapper);
  impl_->physics_actor->GetProperty()->SetLineWidth(3.0);
  impl_->physics_actor->GetProperty()->SetLighting(false);
  impl_->renderer->AddActor(impl_->physics_actor);
  vtkNew<vtkSphereSource> head;
  head->SetRadius(0.0025);
  impl_->physics_glyphs->SetSourceConnection(head->GetOutputPort());
  impl_->physics_glyphs->SetInputData(impl_->physics_points);
  impl_->physics_glyphs->SetColorModeToColorByScalar();
  impl_->physics_glyphs->SetScaleModeToDataScalingOff();
  vtkNew<vtkPolyDataMapper> heads_mapper;
  heads_mapper->SetInputConnection(impl_->physics_glyphs->GetOutputPort());
  heads_mapper->SetScalarModeToUsePointData();
  impl_->physics_points_actor->SetMapper(heads_mapper);
  impl_->renderer->AddActor(impl_->physics_points_actor);
  impl_->label_layout->SetClientData(impl_.get());
  impl_->label_layout->SetCallback([](vtkObject*, unsigned long, void* impl, void*) { static_cast<Impl*>(impl)->layoutLabels(); });
  impl_->renderer->AddObserver(vtkCommand::StartEvent, impl_->label_layout);
  for (auto& label : impl_->labels) {
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetJustificationToCentered();
    label->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetBackgroundOpacity(0.6);
    label->GetTextProperty()->SetVerticalJustificationToCentered();
    impl_->renderer->AddActor2D(label);
  }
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

void PointCloudView::Impl::fillCloud(int budget_points) {
  if (!cloud_source) return;
  const DepthPointCloud& source = *cloud_source;
  // Above the budget the cloud is thinned evenly over the pixel grid (display only; the core keeps
  // every point): up to half of it on a checkerboard, below that every k-th pixel of every k-th row.
  const size_t budget = budget_points > 0 ? static_cast<size_t>(budget_points) : source.size();
  const double thinning = double(source.size()) / std::max<size_t>(1, budget);
  const int grid = thinning <= 2.0 ? 1 : static_cast<int>(std::ceil(std::sqrt(thinning)));
  const bool checkerboard = thinning > 1.0 && grid == 1;
  std::vector<size_t> shown_points;
  shown_points.reserve(std::min(source.size(), budget + budget / 2));
  for (size_t i = 0; i < source.size(); ++i) {
    const Eigen::Vector2i& px = source.pixels[i];
    if (checkerboard ? (px.x() + px.y()) % 2 == 0 : px.x() % grid == 0 && px.y() % grid == 0) shown_points.push_back(i);
  }
  std::vector<PointLabel> point_labels;
  if (labeller) {
    DepthPointCloud shown;
    shown.points.reserve(shown_points.size());
    for (size_t i : shown_points) shown.points.push_back(source.points[i]);
    point_labels = labeller(shown);
  }
  const bool labelled = !point_labels.empty() && point_labels.size() == shown_points.size();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToFloat();
  points->SetNumberOfPoints(static_cast<vtkIdType>(shown_points.size()));
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("colour");
  colours->SetNumberOfTuples(static_cast<vtkIdType>(shown_points.size()));
  const double span = std::max(1e-6, far_m - near_m);
  for (size_t k = 0; k < shown_points.size(); ++k) {
    const size_t i = shown_points[k];
    const Eigen::Vector3f& p = source.points[i];
    points->SetPoint(static_cast<vtkIdType>(k), p.x(), p.y(), p.z());
    // Shade by depth (near bright) and by normal facing for a sense of shape.
    const double nearness = std::clamp((far_m - p.z()) / span, 0.0, 1.0);
    const Eigen::Vector3f& n = source.normals[i];
    const double facing = n.squaredNorm() > 0 ? std::abs(n.z()) : 0.6;
    const double light = 0.35 + 0.65 * facing;
    const PointLabel label = labelled ? point_labels[k] : PointLabel::kBackground;
    if (label == PointLabel::kHand)
      colours->SetTuple3(static_cast<vtkIdType>(k), 255 * light * 0.95, 255 * light * 0.62, 255 * light * 0.45);
    else if (label == PointLabel::kObject)
      colours->SetTuple3(static_cast<vtkIdType>(k), 255 * light * 0.25, 255 * light * 0.55, 255 * light * 0.98);
    else {
      const double dim = labelled ? 0.55 : 1.0;
      colours->SetTuple3(static_cast<vtkIdType>(k), 255 * dim * light * (0.3 + 0.7 * nearness),
                         255 * dim * light * (0.45 + 0.3 * nearness), 255 * dim * light * (1.0 - 0.6 * nearness));
    }
  }
  vtkNew<vtkCellArray> vertices;
  vertices->AllocateExact(1, static_cast<vtkIdType>(shown_points.size()));
  vertices->InsertNextCell(static_cast<vtkIdType>(shown_points.size()));
  for (size_t k = 0; k < shown_points.size(); ++k) vertices->InsertCellPoint(static_cast<vtkIdType>(k));
  cloud->SetPoints(points);
  cloud->SetVerts(vertices);
  cloud->GetPointData()->SetScalars(colours);
  cloud->Modified();
  // Thinned clouds draw bigger points, so that the surfaces stay closed.
  actor->GetProperty()->SetPointSize(grid >= 3 ? 3.0 : 2.0);
}

void PointCloudView::setHandSurface(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals) {
  fillPolyData(impl_->hand, mesh, &normals, Eigen::Isometry3d::Identity());
  impl_->hand_actor->SetVisibility(!mesh.empty());
}

void PointCloudView::setObjectSurface(const TriangleMesh& mesh, const Eigen::Isometry3d& pose) {
  // The mesh is filled in the object's own frame when it is another mesh; the pose moves the actor.
  const std::array<double, 8> fingerprint =
      mesh.empty() ? std::array<double, 8>{}
                   : std::array<double, 8>{double(mesh.vertices.size()), double(mesh.faces.size()), mesh.vertices.front().x(),
                                           mesh.vertices.front().y(), mesh.vertices.front().z(), mesh.vertices.back().x(),
                                           mesh.vertices.back().y(), mesh.vertices.back().z()};
  if (fingerprint != impl_->object_fingerprint) {
    fillPolyData(impl_->object, mesh, nullptr, Eigen::Isometry3d::Identity());
    impl_->object_fingerprint = fingerprint;
    if (mesh.faces.size() > kMaxDrawnObjectTriangles) {
      // A fused surface (~70 000 triangles of 2 mm) is drawn simplified by vertex clustering on a 5 mm
      // grid: a box keeps ~4000 triangles and its shape on screen (display only; the physics keeps its
      // model). Drawn in full it cost 2.4 ms of a 6 ms scrub render in llvmpipe.
      vtkNew<vtkQuadricClustering> simplify;
      simplify->SetInputData(impl_->object);
      simplify->AutoAdjustNumberOfDivisionsOff();
      double bounds[6];
      impl_->object->GetBounds(bounds);
      const double spacing = 0.005;
      simplify->SetNumberOfDivisions(std::max(2, int(std::ceil((bounds[1] - bounds[0]) / spacing))),
                                     std::max(2, int(std::ceil((bounds[3] - bounds[2]) / spacing))),
                                     std::max(2, int(std::ceil((bounds[5] - bounds[4]) / spacing))));
      simplify->Update();
      impl_->object->DeepCopy(simplify->GetOutput());
    }
  }
  impl_->object_actor->SetUserMatrix(vtkMatrixOf(pose));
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

int PointCloudView::physicsLineCount() const { return static_cast<int>(impl_->physics_lines->GetNumberOfLines()); }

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
  return static_cast<int>(impl_->cloud->GetNumberOfPoints());
}

}  // namespace hoi
