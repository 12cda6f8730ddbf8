#include "widgets/finger_palette.h"

#include "hand/hand_model.h"

namespace hoi {

std::array<double, 3> fingerRgb(int finger) {
  static const std::array<double, 3> kColours[kFingerCount] = {
      {0.95, 0.30, 0.30}, {0.95, 0.75, 0.20}, {0.35, 0.85, 0.35}, {0.30, 0.65, 0.95}, {0.75, 0.40, 0.95}};
  return kColours[((finger % kFingerCount) + kFingerCount) % kFingerCount];
}

QColor fingerColour(int finger) {
  const std::array<double, 3> rgb = fingerRgb(finger);
  return QColor::fromRgbF(rgb[0], rgb[1], rgb[2]);
}

}  // namespace hoi
