#pragma once
// Shows one image scaled to fit, aspect kept, with a caption.
#include <QImage>
#include <QString>
#include <QWidget>

namespace hoi {

class ImageView : public QWidget {
  Q_OBJECT
 public:
  explicit ImageView(const QString& caption, QWidget* parent = nullptr);
  void setImage(const QImage& image);
  const QImage& image() const { return image_; }
  QSize sizeHint() const override { return {320, 240}; }

 protected:
  void paintEvent(QPaintEvent* event) override;

 private:
  QString caption_;
  QImage image_;
};

}  // namespace hoi
