#pragma once
// Shows one image scaled to fit (aspect kept), with a caption and markers. Zoom with the mouse wheel
// (around the cursor), pan by dragging with the right or middle button, double-click with the right
// button to fit again. With setEditable(true) a left click reports the image pixel under it (also on a
// marker) and a left drag that starts on a marker with an id moves it; the view only reports these
// intents, it changes no data.
#include <QColor>
#include <QImage>
#include <QPointF>
#include <QString>
#include <QWidget>
#include <optional>
#include <vector>

#include "widgets/image_markers.h"

namespace hoi {

class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(const QString& caption, QWidget* parent = nullptr);
  void setImage(const QImage& image);
  // Markers in image pixel coordinates (integer coordinates at pixel centres), drawn over the image.
  using Marker = ImageMarker;  // widgets/image_markers.h
  void setMarkers(std::vector<Marker> markers);
  // Where to draw marker labels: each wanted text box moved up or down by whole box heights until it
  // overlaps none placed before it (kept where wanted when no nearby slot is free). Returns the boxes'
  // top-left corners, in the order given.
  static std::vector<QPointF> layoutLabels(const std::vector<QRectF>& wanted);
  const std::vector<Marker>& markers() const { return markers_; }
  const QImage& image() const { return image_; }
  QSize sizeHint() const override { return {320, 240}; }

  void setEditable(bool editable);
  bool isEditable() const { return editable_; }

  // View transform: zoom 1 fits the image into the widget; the view centre shows image point
  // viewCentre() (so a resize keeps what is shown). Pan moves it.
  double zoom() const { return zoom_; }
  QPointF viewCentre() const;
  void setZoom(double zoom, const QPointF& anchor_widget);  // keeps the image point under anchor fixed
  void setViewCentre(const QPointF& image_point);
  void resetView();
  // Zooms so that `image_rect` (image pixels) fills the view, centred on it.
  void zoomTo(const QRectF& image_rect);
  // zoomTo the bounding box of the editable markers (else of all), with a margin; false when none.
  bool zoomToMarkers(double margin_px = 40.0);
  // Widget position of image point `pixel` and back (exact inverses).
  QPointF imageToWidget(const QPointF& pixel) const;
  QPointF widgetToImage(const QPointF& widget) const;
  // Widget pixels per image pixel.
  double scale() const;

 signals:
  void pixelClicked(const QPointF& image_pixel);
  void markerMoved(int id, const QPointF& image_pixel);
  void viewChanged();

 protected:
  void paintEvent(QPaintEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;

 private:
  QRectF fittedRect() const;  // image rectangle at zoom 1
  int markerAt(const QPointF& widget) const;
  bool insideImage(const QPointF& pixel) const;  // clicks outside the image are not reported  // index into markers_ of a draggable marker, -1 if none

  QString caption_;
  QImage image_;
  std::vector<Marker> markers_;
  bool editable_ = false;
  double zoom_ = 1.0;
  std::optional<QPointF> centre_px_;  // image point at the view centre; none: the image centre
  std::optional<QPointF> pan_start_;  // widget position where the pan drag started
  QPointF centre_at_pan_start_;
  int dragged_marker_ = -1;     // marker under the left press (a drag once the mouse moves)
  QPointF press_position_;
  bool dragging_ = false;
};

}  // namespace hoi
