#pragma once
// Shows one image scaled to fit, aspect kept, with a caption.
#include <QImage>
#include <QString>
#include <QColor>
#include <QPointF>
#include <QWidget>
#include <vector>

namespace hoi {

class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(const QString& caption, QWidget* parent = nullptr);
  void setImage(const QImage& image);
  // Markers in image pixel coordinates, drawn over the image (e.g. projected fingertips).
  struct Marker {
    QPointF pixel;
    QColor colour;
    QString label;
    bool hollow = false;  // hollow: occluded / not visible
  };
  void setMarkers(std::vector<Marker> markers);
  const std::vector<Marker>& markers() const { return markers_; }
  const QImage& image() const { return image_; }
  QSize sizeHint() const override { return {320, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString caption_;
  QImage image_;
  std::vector<Marker> markers_;
};

}  // namespace hoi
