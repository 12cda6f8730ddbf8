#include "widgets/timeline_widget.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QMouseEvent>
#include <QPainter>
#include <QVBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <algorithm>
#include <cmath>

namespace hoi {

// Ticks of the timeline's markers, aligned with the slider's groove; a click seeks.
class MarkerStrip : public QWidget {
 public:
  MarkerStrip(TimelineWidget* timeline, QSlider* slider) : QWidget(timeline), timeline_(timeline), slider_(slider) {
    setFixedHeight(8);
  }
  void paintEvent(QPaintEvent*) override {
    QPainter painter(this);
    const int count = slider_->maximum() + 1;
    if (count <= 1) return;
    const int x0 = slider_->x() - x() + 6, width = slider_->width() - 12;
    for (const auto& m : timeline_->markers()) {
      const int x = x0 + static_cast<int>(std::lround(double(m.frame) / (count - 1) * width));
      painter.fillRect(QRect(x - 1, 0, 2, height()), m.colour);
    }
  }
  void mousePressEvent(QMouseEvent* event) override {
    const int count = slider_->maximum() + 1;
    const int x0 = slider_->x() - x() + 6, width = std::max(1, slider_->width() - 12);
    const int frame = std::clamp(static_cast<int>(std::lround(double(event->pos().x() - x0) / width * (count - 1))), 0, count - 1);
    timeline_->stepBy(frame - timeline_->currentFrame());
  }

 private:
  TimelineWidget* timeline_;
  QSlider* slider_;
};

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  auto* outer = new QVBoxLayout(this);
  outer->setContentsMargins(6, 2, 6, 2);
  outer->setSpacing(0);
  auto* layout = new QHBoxLayout();
  outer->addLayout(layout);
  auto makeButton = [&](QStyle::StandardPixmap icon, const QString& tip) {
    auto* button = new QToolButton(this);
    button->setIcon(style()->standardIcon(icon));
    button->setToolTip(tip);
    button->setFocusPolicy(Qt::NoFocus);
    layout->addWidget(button);
    return button;
  };
  auto makeTextButton = [&](const QString& text, const QString& tip) {
    auto* button = new QToolButton(this);
    button->setText(text);
    button->setToolTip(tip);
    button->setFocusPolicy(Qt::NoFocus);
    layout->addWidget(button);
    return button;
  };
  auto* first = makeButton(QStyle::SP_MediaSkipBackward, tr("First frame (Home)"));
  auto* back10 = makeTextButton("-10", tr("10 frames back (Shift+Left)"));
  auto* back = makeButton(QStyle::SP_MediaSeekBackward, tr("Previous frame (Left)"));
  play_button_ = makeButton(QStyle::SP_MediaPlay, tr("Play / pause (Space)"));
  auto* forward = makeButton(QStyle::SP_MediaSeekForward, tr("Next frame (Right)"));
  auto* forward10 = makeTextButton("+10", tr("10 frames on (Shift+Right)"));
  auto* last = makeButton(QStyle::SP_MediaSkipForward, tr("Last frame (End)"));
  auto* previous_marker = makeTextButton("<M", tr("Previous marked frame (Shift+M)"));
  auto* next_marker = makeTextButton("M>", tr("Next marked frame (M): implausible (red), contact change (blue), prevented slide (orange), object lost (purple), hand not seen (grey), hand lost (dark grey), recovered (green)"));
  speed_box_ = new QComboBox(this);
  speed_box_->setObjectName("timeline_speed");
  speed_box_->setFocusPolicy(Qt::NoFocus);
  for (double f : {0.25, 0.5, 1.0, 2.0, 4.0}) speed_box_->addItem(QString("%1x").arg(f), f);
  speed_box_->setCurrentIndex(2);
  speed_box_->setToolTip(tr("Playback speed"));
  layout->addWidget(speed_box_);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setFocusPolicy(Qt::NoFocus);
  layout->addWidget(slider_, 1);
  frame_box_ = new QSpinBox(this);
  frame_box_->setToolTip(tr("Frame index"));
  frame_box_->setKeyboardTracking(false);
  layout->addWidget(frame_box_);
  count_label_ = new QLabel(this);
  layout->addWidget(count_label_);
  timer_ = new QTimer(this);
  strip_ = new MarkerStrip(this, slider_);
  outer->addWidget(strip_);

  connect(first, &QToolButton::clicked, this, &TimelineWidget::goToFirst);
  connect(last, &QToolButton::clicked, this, &TimelineWidget::goToLast);
  connect(back10, &QToolButton::clicked, this, [this] { stepBy(-10); });
  connect(forward10, &QToolButton::clicked, this, [this] { stepBy(10); });
  connect(previous_marker, &QToolButton::clicked, this, &TimelineWidget::goToPreviousMarker);
  connect(next_marker, &QToolButton::clicked, this, &TimelineWidget::goToNextMarker);
  connect(speed_box_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          [this](int i) { setSpeed(speed_box_->itemData(i).toDouble()); });
  connect(back, &QToolButton::clicked, this, [this] { stepBy(-1); });
  connect(forward, &QToolButton::clicked, this, [this] { stepBy(1); });
  connect(play_button_, &QToolButton::clicked, this, &TimelineWidget::togglePlay);
  connect(slider_, &QSlider::valueChanged, this, [this](int value) { emit frameRequested(value); });
  connect(frame_box_, qOverload<int>(&QSpinBox::valueChanged), this,
          [this](int value) { emit frameRequested(value); });
  connect(timer_, &QTimer::timeout, this, &TimelineWidget::advanceOnTimer);
  setFrameCount(0, 30.0);
}

void TimelineWidget::setFrameCount(int count, double fps) {
  frame_count_ = std::max(0, count);
  const int last = std::max(0, frame_count_ - 1);
  const QSignalBlocker block_slider(slider_), block_box(frame_box_);
  slider_->setRange(0, last);
  frame_box_->setRange(0, last);
  count_label_->setText(tr("/ %1").arg(last));
  fps_ = std::max(1.0, fps);
  updateInterval();
  setEnabled(frame_count_ > 0);
  strip_->update();
}

void TimelineWidget::updateInterval() { timer_->setInterval(std::max(1, static_cast<int>(1000.0 / (fps_ * speed_)))); }

void TimelineWidget::setSpeed(double factor) {
  speed_ = std::clamp(factor, 0.25, 4.0);
  updateInterval();
  const QSignalBlocker block(speed_box_);
  const int i = speed_box_->findData(speed_);
  if (i >= 0) speed_box_->setCurrentIndex(i);
}

void TimelineWidget::setMarkers(std::vector<Marker> markers) {
  std::sort(markers.begin(), markers.end(), [](const Marker& a, const Marker& b) { return a.frame < b.frame; });
  markers_ = std::move(markers);
  strip_->update();
}

void TimelineWidget::goToFirst() {
  if (frame_count_ > 0) emit frameRequested(0);
}

void TimelineWidget::goToLast() {
  if (frame_count_ > 0) emit frameRequested(frame_count_ - 1);
}

void TimelineWidget::goToNextMarker() {
  for (const Marker& m : markers_)
    if (m.frame > current_) {
      emit frameRequested(m.frame);
      return;
    }
}

void TimelineWidget::goToPreviousMarker() {
  for (auto it = markers_.rbegin(); it != markers_.rend(); ++it)
    if (it->frame < current_) {
      emit frameRequested(it->frame);
      return;
    }
}

void TimelineWidget::setCurrentFrame(int index) {
  current_ = index;
  const QSignalBlocker block_slider(slider_), block_box(frame_box_);
  slider_->setValue(index);
  frame_box_->setValue(index);
}

bool TimelineWidget::isPlaying() const { return timer_->isActive(); }

void TimelineWidget::stepBy(int delta) {
  if (frame_count_ == 0) return;
  emit frameRequested(std::clamp(current_ + delta, 0, frame_count_ - 1));
}

void TimelineWidget::togglePlay() {
  if (isPlaying()) {
    stop();
    return;
  }
  if (frame_count_ == 0) return;
  if (current_ >= frame_count_ - 1) emit frameRequested(0);
  timer_->start();
  play_button_->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
  emit playingChanged(true);
}

void TimelineWidget::stop() {
  if (!timer_->isActive()) return;
  timer_->stop();
  play_button_->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  emit playingChanged(false);
}

void TimelineWidget::advanceOnTimer() {
  if (current_ >= frame_count_ - 1) {
    stop();
    return;
  }
  emit frameRequested(current_ + 1);
}

std::vector<TimelineWidget::Marker> frameEventMarkers(const std::vector<FrameEvent>& events) {
  static const QColor kColours[kFrameEventKindCount] = {QColor(230, 60, 60),  QColor(80, 140, 240), QColor(245, 150, 40),
                                                        QColor(150, 70, 200), QColor(150, 150, 150), QColor(90, 90, 90),
                                                        QColor(60, 180, 90)};
  std::vector<TimelineWidget::Marker> markers;
  for (const FrameEvent& e : events)
    markers.push_back({e.frame, kColours[static_cast<int>(e.kind)], QString(frameEventName(e.kind))});
  return markers;
}

}  // namespace hoi
