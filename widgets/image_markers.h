#pragma once
// What the depth and colour views draw over their images for one frame, without a widget: the
// fingertips of each loaded run (small, in the run's plot colour, in both images) and of the ground
// truth (the finger palette, hollow where hidden). MainWindow adds the labelling markers and hands
// the lists to the two ImageViews.
#include <QColor>
#include <QPointF>
#include <QString>
#include <string>
#include <vector>

#include "geometry/camera.h"

namespace hoi {

struct ResultFrameSummary;
struct GroundTruthFrame;

// One marker in image pixel coordinates (integer coordinates at pixel centres).
struct ImageMarker {
  QPointF pixel;
  QColor colour;
  QString label;
  bool hollow = false;       // occluded / not visible
  int id = -1;               // >= 0: can be dragged in editable mode (reported with this id)
  Qt::PenStyle outline = Qt::SolidLine;
  bool selected = false;     // drawn with a ring
  double radius = 4.0;       // widget pixels
};

struct RunFrameTips {
  std::string mode;                            // the run's mode, written beside its thumb
  const ResultFrameSummary* frame = nullptr;   // null: the run does not cover the frame
};

struct ImageMarkerInputs {
  std::vector<RunFrameTips> runs;              // in load order (the k-th takes seriesColour(k))
  const GroundTruthFrame* truth = nullptr;     // null without ground truth for the frame
  PinholeIntrinsics depth_camera;              // the tips' 3D positions are projected with it
  bool labelling = false;                      // the truth is drawn small and unnamed behind the labels
};

struct ImageMarkers {
  std::vector<ImageMarker> colour, depth;
};

ImageMarkers imageMarkersOf(const ImageMarkerInputs& inputs);

}  // namespace hoi
