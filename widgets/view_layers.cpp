#include "widgets/view_layers.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkFloatArray.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkProperty.h>
#include <vtkQuadricClustering.h>
#include <vtkSmartPointer.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "widgets/finger_palette.h"
#include "widgets/point_cloud_view.h"

namespace hoi {

namespace {
constexpr size_t kMaxDrawnObjectTriangles = 20000;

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

}  // namespace

// ---------------------------------------------------------------------------------------------- cloud

CloudLayer::CloudLayer(vtkRenderer* renderer) {
  mapper_->SetInputData(cloud_);
  mapper_->SetScalarModeToUsePointData();
  actor_->SetMapper(mapper_);
  actor_->GetProperty()->SetPointSize(2.0);
  renderer->AddActor(actor_);
}

void CloudLayer::fill(const DepthPointCloud& source, int budget_points, const Labeller& labeller, double near_m,
                      double far_m) {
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
  cloud_->SetPoints(points);
  cloud_->SetVerts(vertices);
  cloud_->GetPointData()->SetScalars(colours);
  cloud_->Modified();
  // Thinned clouds draw bigger points, so that the surfaces stay closed.
  actor_->GetProperty()->SetPointSize(grid >= 3 ? 3.0 : 2.0);
}

// ---------------------------------------------------------------------------------------------- surfaces

namespace {
// A translucent surface of one colour, hidden until it has a mesh.
void addSurface(vtkRenderer* renderer, vtkPolyData* surface, vtkPolyDataMapper* mapper, vtkActor* actor,
                const std::array<double, 3>& rgb, double opacity) {
  mapper->SetInputData(surface);
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(rgb[0], rgb[1], rgb[2]);
  actor->GetProperty()->SetOpacity(opacity);
  actor->SetVisibility(false);
  renderer->AddActor(actor);
}
}  // namespace

HandSurfaceLayer::HandSurfaceLayer(vtkRenderer* renderer) {
  addSurface(renderer, surface_, mapper_, actor_, {0.93, 0.72, 0.60}, 0.55);  // skin
}

void HandSurfaceLayer::setMesh(const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& normals) {
  fillPolyData(surface_, mesh, &normals, Eigen::Isometry3d::Identity());
  actor_->SetVisibility(!mesh.empty());
}

ObjectSurfaceLayer::ObjectSurfaceLayer(vtkRenderer* renderer) {
  addSurface(renderer, surface_, mapper_, actor_, {0.25, 0.50, 0.90}, 0.45);  // blue
  // Displacement: from the object's blue (no motion) to red at kDisplacementColourMaxMm and beyond.
  colours_->SetHueRange(0.62, 0.0);
  colours_->SetSaturationRange(0.75, 0.9);
  colours_->SetValueRange(0.9, 0.95);
  colours_->SetTableRange(0.0, kDisplacementColourMaxMm);
  colours_->Build();
  mapper_->SetLookupTable(colours_);
  mapper_->SetScalarRange(0.0, kDisplacementColourMaxMm);
  mapper_->ScalarVisibilityOff();
  scale_bar_->SetLookupTable(colours_);
  scale_bar_->SetTitle("deformed\n(mm)");
  scale_bar_->SetLabelFormat("%.0f");
  scale_bar_->SetNumberOfLabels(3);
  scale_bar_->SetMaximumWidthInPixels(70);
  scale_bar_->SetMaximumHeightInPixels(220);
  scale_bar_->SetPosition(0.86, 0.05);
  scale_bar_->SetWidth(0.12);
  scale_bar_->SetHeight(0.4);
  scale_bar_->SetVisibility(false);
  renderer->AddActor2D(scale_bar_);
}

void ObjectSurfaceLayer::setMesh(const TriangleMesh& mesh, const Eigen::Isometry3d& pose,
                                 const DeformationGraph* deformation) {
  // The mesh is filled in the object's own frame when it is another mesh; the pose moves the actor.
  const std::array<double, 8> fingerprint =
      mesh.empty() ? std::array<double, 8>{}
                   : std::array<double, 8>{double(mesh.vertices.size()), double(mesh.faces.size()), mesh.vertices.front().x(),
                                           mesh.vertices.front().y(), mesh.vertices.front().z(), mesh.vertices.back().x(),
                                           mesh.vertices.back().y(), mesh.vertices.back().z()};
  if (fingerprint != fingerprint_) {
    surface_->GetPointData()->SetScalars(nullptr);
    fillPolyData(surface_, mesh, nullptr, Eigen::Isometry3d::Identity());
    fingerprint_ = fingerprint;
    if (mesh.faces.size() > kMaxDrawnObjectTriangles) {
      // A fused surface (~70 000 triangles of 2 mm) is drawn simplified by vertex clustering on a 5 mm
      // grid: a box keeps ~4000 triangles and its shape on screen (display only; the physics keeps its
      // model). Drawn in full it cost 2.4 ms of a 6 ms scrub render in llvmpipe.
      vtkNew<vtkQuadricClustering> simplify;
      simplify->SetInputData(surface_);
      simplify->AutoAdjustNumberOfDivisionsOff();
      double bounds[6];
      surface_->GetBounds(bounds);
      const double spacing = 0.005;
      simplify->SetNumberOfDivisions(std::max(2, int(std::ceil((bounds[1] - bounds[0]) / spacing))),
                                     std::max(2, int(std::ceil((bounds[3] - bounds[2]) / spacing))),
                                     std::max(2, int(std::ceil((bounds[5] - bounds[4]) / spacing))));
      simplify->Update();
      surface_->DeepCopy(simplify->GetOutput());
    }
    canonical_points_->DeepCopy(surface_->GetPoints() ? surface_->GetPoints() : vtkNew<vtkPoints>().Get());
    warped_ = false;
  }
  largest_displacement_mm_ = 0.0;
  const bool deform = deformation && !deformation->empty() && !mesh.empty();
  if (deform) {
    // The drawn vertices through D (canonical): the deformed surface, and how far each moved.
    const vtkIdType count = canonical_points_->GetNumberOfPoints();
    vtkNew<vtkPoints> warped;
    warped->SetDataTypeToFloat();
    warped->SetNumberOfPoints(count);
    vtkNew<vtkFloatArray> displacement;
    displacement->SetName("deformation_mm");
    displacement->SetNumberOfTuples(count);
    for (vtkIdType i = 0; i < count; ++i) {
      double p[3];
      canonical_points_->GetPoint(i, p);
      const Eigen::Vector3d x(p[0], p[1], p[2]);
      const Eigen::Vector3d y = deformation->warp(x);
      warped->SetPoint(i, y.x(), y.y(), y.z());
      const double mm = 1000.0 * (y - x).norm();
      displacement->SetValue(i, static_cast<float>(mm));
      largest_displacement_mm_ = std::max(largest_displacement_mm_, mm);
    }
    surface_->SetPoints(warped);
    surface_->GetPointData()->SetScalars(displacement);
    surface_->GetPointData()->SetNormals(nullptr);
    surface_->Modified();
    warped_ = true;
  } else if (warped_) {
    vtkNew<vtkPoints> canonical;
    canonical->DeepCopy(canonical_points_);
    surface_->SetPoints(canonical);
    surface_->GetPointData()->SetScalars(nullptr);
    surface_->Modified();
    warped_ = false;
  }
  setColoured(coloured_);
  actor_->SetUserMatrix(vtkMatrixOf(pose));
  actor_->SetVisibility(!mesh.empty());
}

void ObjectSurfaceLayer::setColoured(bool colour) {
  coloured_ = colour;
  mapper_->SetScalarVisibility(warped_ && colour);
  scale_bar_->SetVisibility(warped_ && colour);
}

// ---------------------------------------------------------------------------------------------- deformation graph

DeformationGraphLayer::DeformationGraphLayer(vtkRenderer* renderer, vtkLookupTable* colours) {
  vtkNew<vtkSphereSource> marker;
  marker->SetRadius(0.0015);
  marker->SetThetaResolution(8);
  marker->SetPhiResolution(8);
  glyphs_->SetSourceConnection(marker->GetOutputPort());
  glyphs_->SetInputData(nodes_);
  glyphs_->SetScaleModeToDataScalingOff();
  glyphs_->SetColorModeToColorByScalar();
  vtkNew<vtkPolyDataMapper> node_mapper;
  node_mapper->SetInputConnection(glyphs_->GetOutputPort());
  node_mapper->SetLookupTable(colours);
  node_mapper->SetScalarRange(0.0, ObjectSurfaceLayer::kDisplacementColourMaxMm);
  node_mapper->SetScalarModeToUsePointData();
  nodes_actor_->SetMapper(node_mapper);
  nodes_actor_->SetVisibility(false);
  renderer->AddActor(nodes_actor_);
  vtkNew<vtkPolyDataMapper> edge_mapper;
  edge_mapper->SetInputData(edges_);
  edge_mapper->ScalarVisibilityOff();
  edges_actor_->SetMapper(edge_mapper);
  edges_actor_->GetProperty()->SetColor(0.80, 0.80, 0.84);
  edges_actor_->GetProperty()->SetOpacity(0.35);
  edges_actor_->SetVisibility(false);
  renderer->AddActor(edges_actor_);
}

void DeformationGraphLayer::setGraph(const DeformationGraph* graph, const Eigen::Isometry3d& pose) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> displacement;
  displacement->SetName("deformation_mm");
  vtkNew<vtkCellArray> lines;
  if (graph) {
    const std::vector<DeformationNode>& nodes = graph->nodes();
    for (const DeformationNode& g : nodes) {
      const Eigen::Vector3d y = graph->warp(g.position);  // D(g_j), canonical
      points->InsertNextPoint(y.x(), y.y(), y.z());
      displacement->InsertNextValue(static_cast<float>(1000.0 * (y - g.position).norm()));
    }
    for (size_t j = 0; j < nodes.size(); ++j)
      for (int k : nodes[j].neighbours)
        // Each edge once (an edge one way only is drawn from its one end).
        if (static_cast<size_t>(k) > j ||
            std::find(nodes[k].neighbours.begin(), nodes[k].neighbours.end(), static_cast<int>(j)) == nodes[k].neighbours.end()) {
          const vtkIdType ids[2] = {static_cast<vtkIdType>(j), static_cast<vtkIdType>(k)};
          lines->InsertNextCell(2, ids);
        }
  }
  nodes_->SetPoints(points);
  nodes_->GetPointData()->SetScalars(displacement);
  nodes_->Modified();
  edges_->SetPoints(points);
  edges_->SetLines(lines);
  edges_->Modified();
  nodes_actor_->SetUserMatrix(vtkMatrixOf(pose));
  edges_actor_->SetUserMatrix(vtkMatrixOf(pose));
  setVisible(visible_);
}

void DeformationGraphLayer::setVisible(bool visible) {
  visible_ = visible;
  const bool shown = visible && nodes_->GetNumberOfPoints() > 0;
  nodes_actor_->SetVisibility(shown);
  edges_actor_->SetVisibility(shown);
}

// ---------------------------------------------------------------------------------------------- tips

FingertipLayer::FingertipLayer(vtkRenderer* renderer) {
  vtkNew<vtkSphereSource> marker;
  marker->SetRadius(0.004);
  marker->SetThetaResolution(12);
  marker->SetPhiResolution(12);
  glyphs_->SetSourceConnection(marker->GetOutputPort());
  glyphs_->SetInputData(tips_);
  glyphs_->SetColorModeToColorByScalar();
  glyphs_->SetScaleModeToDataScalingOff();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(glyphs_->GetOutputPort());
  mapper->SetScalarModeToUsePointData();
  actor_->SetMapper(mapper);
  actor_->SetVisibility(false);
  renderer->AddActor(actor_);
}

void FingertipLayer::setTips(const std::vector<Eigen::Vector3d>& tips) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("finger");
  for (size_t i = 0; i < tips.size(); ++i) {
    points->InsertNextPoint(tips[i].x(), tips[i].y(), tips[i].z());
    const std::array<double, 3> c = fingerRgb(static_cast<int>(i));
    colours->InsertNextTuple3(255 * c[0], 255 * c[1], 255 * c[2]);
  }
  tips_->SetPoints(points);
  tips_->GetPointData()->SetScalars(colours);
  tips_->Modified();
  actor_->SetVisibility(!tips.empty());
}

// ---------------------------------------------------------------------------------------------- physics

PhysicsLayer::PhysicsLayer(vtkRenderer* renderer) : renderer_(renderer) {
  vtkNew<vtkPolyDataMapper> lines_mapper;
  lines_mapper->SetInputData(lines_);
  lines_mapper->SetScalarModeToUseCellData();
  lines_actor_->SetMapper(lines_mapper);
  lines_actor_->GetProperty()->SetLineWidth(3.0);
  lines_actor_->GetProperty()->SetLighting(false);
  lines_actor_->SetVisibility(false);
  renderer->AddActor(lines_actor_);
  vtkNew<vtkSphereSource> head;
  head->SetRadius(0.0025);
  glyphs_->SetSourceConnection(head->GetOutputPort());
  glyphs_->SetInputData(points_);
  glyphs_->SetColorModeToColorByScalar();
  glyphs_->SetScaleModeToDataScalingOff();
  vtkNew<vtkPolyDataMapper> points_mapper;
  points_mapper->SetInputConnection(glyphs_->GetOutputPort());
  points_mapper->SetScalarModeToUsePointData();
  points_actor_->SetMapper(points_mapper);
  points_actor_->SetVisibility(false);
  renderer->AddActor(points_actor_);
  label_layout_->SetClientData(this);
  label_layout_->SetCallback([](vtkObject*, unsigned long, void* layer, void*) { static_cast<PhysicsLayer*>(layer)->layoutLabels(); });
  observer_ = renderer->AddObserver(vtkCommand::StartEvent, label_layout_);
  for (auto& label : labels_) {
    label->GetTextProperty()->SetFontSize(13);
    label->GetTextProperty()->SetJustificationToCentered();
    label->GetTextProperty()->SetBackgroundColor(0.1, 0.1, 0.1);
    label->GetTextProperty()->SetBackgroundOpacity(0.6);
    label->GetTextProperty()->SetVerticalJustificationToCentered();
    label->SetVisibility(false);
    renderer->AddActor2D(label);
  }
}

PhysicsLayer::~PhysicsLayer() { renderer_->RemoveObserver(observer_); }

void PhysicsLayer::show(const PhysicsGeometry& geometry) {
  vtkNew<vtkPoints> line_points;
  vtkNew<vtkCellArray> line_cells;
  vtkNew<vtkUnsignedCharArray> line_colours;
  line_colours->SetNumberOfComponents(4);
  line_colours->SetName("colour");
  for (const ColouredSegment& s : geometry.segments) {
    const vtkIdType ids[2] = {line_points->InsertNextPoint(s.from.data()), line_points->InsertNextPoint(s.to.data())};
    line_cells->InsertNextCell(2, ids);
    line_colours->InsertNextTuple4(255 * s.rgba[0], 255 * s.rgba[1], 255 * s.rgba[2], 255 * s.rgba[3]);
  }
  lines_->SetPoints(line_points);
  lines_->SetLines(line_cells);
  lines_->GetCellData()->SetScalars(line_colours);
  lines_->Modified();
  lines_actor_->SetVisibility(!geometry.segments.empty());
  vtkNew<vtkPoints> heads;
  vtkNew<vtkUnsignedCharArray> head_colours;
  head_colours->SetNumberOfComponents(3);
  head_colours->SetName("colour");
  for (const ColouredPoint& p : geometry.points) {
    heads->InsertNextPoint(p.at.data());
    head_colours->InsertNextTuple3(255 * p.rgb[0], 255 * p.rgb[1], 255 * p.rgb[2]);
  }
  points_->SetPoints(heads);
  points_->GetPointData()->SetScalars(head_colours);
  points_->Modified();
  points_actor_->SetVisibility(!geometry.points.empty());
  for (auto& label : labels_) label->SetVisibility(false);
  for (const AnchoredLabel& l : geometry.labels) {
    if (l.finger < 0 || l.finger >= static_cast<int>(labels_.size())) continue;
    vtkTextActor* label = labels_[l.finger];
    label->SetInput(l.text.c_str());
    label->GetTextProperty()->SetColor(l.rgb[0], l.rgb[1], l.rgb[2]);
    label->SetVisibility(true);
    label_anchors_[l.finger] = l.anchor;
  }
}

// Neighbouring fingers' contacts lie 2 cm apart, and their labels are wider than that on screen.
// Before each render (the camera may have moved) the labels are stacked in rows.
void PhysicsLayer::layoutLabels() {
  constexpr double kRowPx = 18.0, kCharPx = 7.5;  // font size 13
  std::vector<QPointF> anchors;
  std::vector<double> widths;
  std::vector<int> fingers;
  for (int f = 0; f < static_cast<int>(labels_.size()); ++f) {
    if (!labels_[f]->GetVisibility()) continue;
    double display[3];
    const Eigen::Vector3d& world = label_anchors_[f];
    renderer_->SetWorldPoint(world.x(), world.y(), world.z(), 1.0);
    renderer_->WorldToDisplay();
    renderer_->GetDisplayPoint(display);
    const double width = kCharPx * static_cast<double>(std::strlen(labels_[f]->GetInput() ? labels_[f]->GetInput() : ""));
    // A contact near the view's edge keeps its label inside the view (the rows below see it there).
    if (labelAnchorOnScreen(QPointF(display[0], display[1])))
      display[0] = labelCentreInView(display[0], width, renderer_->GetSize()[0]);
    anchors.emplace_back(display[0], display[1]);
    widths.push_back(width);
    fingers.push_back(f);
  }
  const std::vector<double> offsets = stackedLabelOffsets(anchors, widths, kRowPx);
  for (size_t k = 0; k < fingers.size(); ++k) {
    if (labelAnchorOnScreen(anchors[k]))
      labels_[fingers[k]]->SetDisplayPosition(static_cast<int>(std::lround(anchors[k].x())),
                                             static_cast<int>(std::lround(anchors[k].y() + offsets[k])));
    else
      labels_[fingers[k]]->SetDisplayPosition(-10000, -10000);  // behind the camera: off the screen
  }
}

}  // namespace hoi
