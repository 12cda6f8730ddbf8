#include "widgets/image_view.h"

#include <QPainter>

namespace hoi {

ImageView::ImageView(const QString& caption, QWidget* parent) : QWidget(parent), caption_(caption) {
  setMinimumSize(160, 120);
  setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Expanding);
}

void ImageView::setImage(const QImage& image) {
  image_ = image;
  update();
}

void ImageView::setMarkers(std::vector<Marker> markers) {
  markers_ = std::move(markers);
  update();
}

void ImageView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.fillRect(rect(), QColor(30, 30, 34));
  if (!image_.isNull()) {
    const QSize fitted = image_.size().scaled(size(), Qt::KeepAspectRatio);
    const QRect target(QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted);
    painter.setRenderHint(QPainter::SmoothPixmapTransform);
    painter.drawImage(target, image_);
    // Pixel centre (u, v) lies at target + ((u + 0.5), (v + 0.5)) * scale.
    const double scale = static_cast<double>(target.width()) / image_.width();
    painter.setRenderHint(QPainter::Antialiasing);
    for (const Marker& m : markers_) {
      const QPointF at(target.left() + (m.pixel.x() + 0.5) * scale, target.top() + (m.pixel.y() + 0.5) * scale);
      painter.setPen(QPen(m.colour, 2.0));
      painter.setBrush(m.hollow ? Qt::NoBrush : QBrush(m.colour));
      painter.drawEllipse(at, 4.0, 4.0);
      if (!m.label.isEmpty()) painter.drawText(at + QPointF(6, -6), m.label);
    }
  } else {
    painter.setPen(QColor(150, 150, 150));
    painter.drawText(rect(), Qt::AlignCenter, tr("no image"));
  }
  painter.setPen(Qt::white);
  painter.drawText(rect().adjusted(6, 4, -6, -4), Qt::AlignTop | Qt::AlignLeft, caption_);
}

}  // namespace hoi
