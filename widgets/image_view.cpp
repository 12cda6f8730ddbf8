#include "widgets/image_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

namespace hoi {

namespace {
constexpr double kMinZoom = 1.0, kMaxZoom = 32.0;
constexpr double kGrabRadius = 9.0;     // widget pixels around a marker that start a drag
constexpr double kDragThreshold = 4.0;  // widget pixels the mouse moves before a press becomes a drag
}  // namespace

ImageView::ImageView(const QString& caption, QWidget* parent) : QWidget(parent), caption_(caption) {
  setMinimumSize(160, 120);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
  setMouseTracking(false);
}

void ImageView::setImage(const QImage& image) {
  if (image.size() != image_.size()) {
    zoom_ = 1.0;
    centre_px_.reset();
  }
  // RGB32 is what the raster paint engine draws without a conversion at every paint.
  image_ = image.format() == QImage::Format_RGB32 ? image : image.convertToFormat(QImage::Format_RGB32);
  update();
}

void ImageView::setMarkers(std::vector<Marker> markers) {
  markers_ = std::move(markers);
  dragged_marker_ = -1;
  update();
}

void ImageView::setEditable(bool editable) {
  editable_ = editable;
  setCursor(editable ? Qt::CrossCursor : Qt::ArrowCursor);
  update();
}

QRectF ImageView::fittedRect() const {
  if (image_.isNull()) return QRectF(rect());
  const QSizeF fitted = QSizeF(image_.size()).scaled(QSizeF(size()), Qt::KeepAspectRatio);
  return QRectF(QPointF((width() - fitted.width()) / 2.0, (height() - fitted.height()) / 2.0), fitted);
}

double ImageView::scale() const {
  return image_.isNull() ? 1.0 : fittedRect().width() / image_.width() * zoom_;
}

QPointF ImageView::viewCentre() const {
  return centre_px_.value_or(QPointF((image_.width() - 1) / 2.0, (image_.height() - 1) / 2.0));
}

// Image point p (pixel centres at integers) is drawn at the widget centre + (p - viewCentre()) * scale;
// at zoom 1 with the default centre this is the fitted rectangle.
QPointF ImageView::imageToWidget(const QPointF& pixel) const {
  return QPointF(width() / 2.0, height() / 2.0) + (pixel - viewCentre()) * scale();
}

QPointF ImageView::widgetToImage(const QPointF& widget) const {
  return viewCentre() + (widget - QPointF(width() / 2.0, height() / 2.0)) / scale();
}

void ImageView::setZoom(double zoom, const QPointF& anchor_widget) {
  zoom = std::clamp(zoom, kMinZoom, kMaxZoom);
  const QPointF anchored = widgetToImage(anchor_widget);
  zoom_ = zoom;
  if (zoom_ == kMinZoom) {
    centre_px_.reset();
  } else {  // keep the image point under the anchor where it is
    centre_px_ = anchored - (anchor_widget - QPointF(width() / 2.0, height() / 2.0)) / scale();
  }
  update();
  emit viewChanged();
}

void ImageView::setViewCentre(const QPointF& image_point) {
  centre_px_ = image_point;
  update();
  emit viewChanged();
}

void ImageView::resetView() {
  zoom_ = 1.0;
  centre_px_.reset();
  update();
  emit viewChanged();
}

void ImageView::zoomTo(const QRectF& image_rect) {
  if (image_.isNull() || image_rect.isEmpty()) return;
  const double base = fittedRect().width() / image_.width();
  zoom_ = std::clamp(std::min(width() / (image_rect.width() * base), height() / (image_rect.height() * base)),
                     kMinZoom, kMaxZoom);
  centre_px_ = image_rect.center();
  update();
  emit viewChanged();
}

bool ImageView::zoomToMarkers(double margin_px) {
  // The editable markers (the labels) when there are some, else all.
  std::vector<Marker> chosen;
  for (const Marker& m : markers_)
    if (m.id >= 0) chosen.push_back(m);
  if (chosen.empty()) chosen = markers_;
  if (chosen.empty()) return false;
  QPointF low = chosen.front().pixel, high = low;
  for (const Marker& m : chosen) {
    low = QPointF(std::min(low.x(), m.pixel.x()), std::min(low.y(), m.pixel.y()));
    high = QPointF(std::max(high.x(), m.pixel.x()), std::max(high.y(), m.pixel.y()));
  }
  zoomTo(QRectF(low, high).adjusted(-margin_px, -margin_px, margin_px, margin_px));
  return true;
}

bool ImageView::insideImage(const QPointF& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() <= image_.width() - 0.5 && pixel.y() <= image_.height() - 0.5;
}

int ImageView::markerAt(const QPointF& widget) const {
  int best = -1;
  double best_distance = kGrabRadius;
  for (size_t k = 0; k < markers_.size(); ++k) {
    if (markers_[k].id < 0) continue;
    const QPointF d = imageToWidget(markers_[k].pixel) - widget;
    const double distance = std::hypot(d.x(), d.y());
    if (distance <= best_distance) {
      best_distance = distance;
      best = static_cast<int>(k);
    }
  }
  return best;
}

void ImageView::wheelEvent(QWheelEvent* event) {
  if (image_.isNull()) return;
  const double steps = event->angleDelta().y() / 120.0;
  setZoom(zoom_ * std::pow(1.25, steps), event->position());
  event->accept();
}

void ImageView::mousePressEvent(QMouseEvent* event) {
  if (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton) {
    pan_start_ = event->localPos();
    centre_at_pan_start_ = viewCentre();
    return;
  }
  if (event->button() != Qt::LeftButton || !editable_ || image_.isNull()) return;
  press_position_ = event->localPos();
  dragging_ = false;
  dragged_marker_ = markerAt(event->localPos());
  if (dragged_marker_ < 0 && insideImage(widgetToImage(event->localPos())))
    emit pixelClicked(widgetToImage(event->localPos()));
}

void ImageView::mouseMoveEvent(QMouseEvent* event) {
  if (pan_start_) {
    setViewCentre(centre_at_pan_start_ - (event->localPos() - *pan_start_) / scale());
    return;
  }
  if (dragged_marker_ >= 0) {
    const QPointF moved = event->localPos() - press_position_;
    if (!dragging_ && std::hypot(moved.x(), moved.y()) < kDragThreshold) return;
    dragging_ = true;
    markers_[dragged_marker_].pixel = widgetToImage(event->localPos());  // preview only
    update();
  }
}

void ImageView::mouseReleaseEvent(QMouseEvent* event) {
  if (pan_start_ && (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton)) {
    pan_start_.reset();
    return;
  }
  if (event->button() == Qt::LeftButton && dragged_marker_ >= 0) {
    const int id = markers_[dragged_marker_].id;
    dragged_marker_ = -1;
    if (dragging_) {
      const QPointF to = widgetToImage(event->localPos());
      emit markerMoved(id, QPointF(std::clamp(to.x(), -0.5, image_.width() - 0.5),
                                   std::clamp(to.y(), -0.5, image_.height() - 0.5)));
    }
    else
      emit pixelClicked(widgetToImage(press_position_));  // a click on a marker is a click
    dragging_ = false;
  }
}

void ImageView::mouseDoubleClickEvent(QMouseEvent* event) {
  // A left double-click is the second click of a pair already reported as a press: ignored, so that
  // it does not place the next fingertip on the same spot.
  if (event->button() == Qt::RightButton || event->button() == Qt::MiddleButton) resetView();
}

std::vector<QPointF> ImageView::layoutLabels(const std::vector<QRectF>& wanted) {
  std::vector<QRectF> placed;
  std::vector<QPointF> corners;
  for (const QRectF& box : wanted) {
    QRectF chosen = box;
    // Try the wanted place, then one box height up, one down, two up, two down, ...
    for (int attempt = 0; attempt <= 8; ++attempt) {
      const int steps = (attempt + 1) / 2 * (attempt % 2 == 1 ? -1 : 1);
      const QRectF candidate = box.translated(0.0, steps * box.height());
      const bool free = std::none_of(placed.begin(), placed.end(),
                                     [&](const QRectF& other) { return other.intersects(candidate); });
      if (free) {
        chosen = candidate;
        break;
      }
    }
    placed.push_back(chosen);
    corners.push_back(chosen.topLeft());
  }
  return corners;
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(30, 30, 34));
  if (!image_.isNull()) {
    const QRectF target(imageToWidget(QPointF(-0.5, -0.5)), imageToWidget(QPointF(image_.width() - 0.5, image_.height() - 0.5)));
    // Nearest-neighbour sampling: real pixels when zoomed in for labelling, and a cheap scaled draw
    // when scrubbing (smooth downscaling of a 640x480 image costs ~8 ms a paint in software).
    painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
    painter.drawImage(target, image_);
    painter.setRenderHint(QPainter::Antialiasing);
    // A label's baseline starts above and right of its marker; layoutLabels moves the boxes apart.
    std::vector<QPointF> baselines;
    std::vector<QRectF> wanted_labels;
    for (const Marker& m : markers_) {
      if (m.label.isEmpty()) continue;
      baselines.push_back(imageToWidget(m.pixel) + QPointF(m.radius + 3, -m.radius - 2));
      wanted_labels.push_back(QRectF(painter.fontMetrics().boundingRect(m.label)).translated(baselines.back()));
    }
    const std::vector<QPointF> label_corners = layoutLabels(wanted_labels);
    size_t next_label = 0;
    for (const Marker& m : markers_) {
      const QPointF at = imageToWidget(m.pixel);
      QPen pen(m.colour, 2.0, m.outline);
      painter.setPen(pen);
      painter.setBrush(m.hollow ? Qt::NoBrush : QBrush(m.colour));
      painter.drawEllipse(at, m.radius, m.radius);
      if (m.selected) {
        painter.setPen(QPen(Qt::white, 1.5));
        painter.setBrush(Qt::NoBrush);
        painter.drawEllipse(at, m.radius + 4.0, m.radius + 4.0);
      }
      if (!m.label.isEmpty()) {
        painter.setPen(m.colour);
        const QPointF moved = label_corners[next_label] - wanted_labels[next_label].topLeft();
        painter.drawText(baselines[next_label] + moved, m.label);
        ++next_label;
      }
    }
  } else {
    painter.setPen(QColor(150, 150, 150));
    painter.drawText(rect(), Qt::AlignCenter, tr("no image"));
  }
  painter.setPen(Qt::white);
  QString caption = caption_;
  if (zoom_ > 1.0) caption += QString("  (zoom %1x)").arg(zoom_, 0, 'f', 1);
  if (editable_) caption += tr("  - labelling");
  painter.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignTop | Qt::AlignLeft, caption);
}

}  // namespace hoi
