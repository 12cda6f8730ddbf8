#pragma once
// The fingers' colours, thumb..pinky: the one palette of every view that draws a finger (the 3D
// view's tips, contacts and labels, the 2D markers, the labelling toolbar, the plots).
#include <QColor>
#include <array>

namespace hoi {

// Components in [0, 1]; any integer finger wraps to thumb..pinky.
std::array<double, 3> fingerRgb(int finger);
QColor fingerColour(int finger);

}  // namespace hoi
