#include "widgets/image_markers.h"

#include "eval/metric_plots.h"
#include "hand/hand_model.h"
#include "io/ground_truth.h"
#include "pipeline/results_io.h"
#include "widgets/finger_palette.h"

namespace hoi {

ImageMarkers imageMarkersOf(const ImageMarkerInputs& inputs) {
  ImageMarkers out;
  for (size_t k = 0; k < inputs.runs.size(); ++k) {
    const ResultFrameSummary* r = inputs.runs[k].frame;
    if (!r) continue;
    const auto c = seriesColour(k);
    for (int f = 0; f < kFingerCount; ++f) {
      ImageMarker m;
      m.pixel = QPointF(r->tips_px[f].x(), r->tips_px[f].y());
      m.colour = QColor(c[0], c[1], c[2]);
      m.radius = 3.0;
      if (f == 0) m.label = QString::fromStdString(inputs.runs[k].mode);
      out.colour.push_back(m);
      ImageMarker d;
      const Eigen::Vector2d p = inputs.depth_camera.project(r->tips_m[f]);
      d.pixel = QPointF(p.x(), p.y());
      d.colour = m.colour;
      d.radius = 2.5;
      out.depth.push_back(d);
    }
  }
  if (const GroundTruthFrame* gt = inputs.truth) {
    for (int f = 0; f < kFingerCount; ++f) {
      ImageMarker m;
      m.pixel = QPointF(gt->tips_px[f].x(), gt->tips_px[f].y());
      m.colour = fingerColour(f);
      m.hollow = !gt->tips_visible[f];
      m.label = inputs.labelling ? QString() : QString::fromStdString(fingerNames()[f]);
      m.radius = inputs.labelling ? 2.5 : 4.0;  // dimmed behind the labels while labelling
      out.colour.push_back(m);
      ImageMarker d;
      const Eigen::Vector2d p = inputs.depth_camera.project(gt->tips_m[f]);
      d.pixel = QPointF(p.x(), p.y());
      d.colour = fingerColour(f);
      d.hollow = !gt->tips_visible[f];
      out.depth.push_back(d);
    }
  }
  return out;
}

}  // namespace hoi
