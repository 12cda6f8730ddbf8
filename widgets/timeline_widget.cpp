#include "widgets/timeline_widget.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QSignalBlocker>
#include <QSlider>
#include <QSpinBox>
#include <QStyle>
#include <QTimer>
#include <QToolButton>
#include <algorithm>

namespace hoi {

TimelineWidget::TimelineWidget(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(6, 2, 6, 2);
  auto makeButton = [&](QStyle::StandardPixmap icon, const QString& tip) {
    auto* button = new QToolButton(this);
    button->setIcon(style()->standardIcon(icon));
    button->setToolTip(tip);
    button->setFocusPolicy(Qt::NoFocus);
    layout->addWidget(button);
    return button;
  };
  auto* back = makeButton(QStyle::SP_MediaSeekBackward, tr("Previous frame (Left)"));
  play_button_ = makeButton(QStyle::SP_MediaPlay, tr("Play / pause (Space)"));
  auto* forward = makeButton(QStyle::SP_MediaSeekForward, tr("Next frame (Right)"));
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
  timer_->setInterval(static_cast<int>(1000.0 / std::max(1.0, fps)));
  setEnabled(frame_count_ > 0);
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

}  // namespace hoi
