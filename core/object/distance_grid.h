#pragma once
// An object model's signed distance on a regular grid, for the physics (Eqs. 3, 9-11 ask the
// distance and its normal thousands of times a frame). Inside the grid a query is the trilinear
// interpolation of the eight nodes around it; the normal, the central differences of the same field
// (ObjectShape::normal), is then its gradient within the cell. A node takes the model's own
// distance the first time a query needs it and keeps it: the hand visits a small part of the grid,
// and no frame waits for the whole of it. Near the surface the grid differs from the model only by
// the interpolation (docs/tracker.md, "The fused model as a distance grid", gives the measured
// error); beyond the grid the model answers itself.
#include <memory>

#include "object/object_shape.h"

namespace hoi {

// The grid covers the bounding box of `model`'s mesh grown by `margin_m` on every side, with nodes
// `spacing_m` apart. The model must answer signedDistance from any thread (queries may be concurrent).
// Throws InputError for a spacing or margin that is not positive and finite, or a grid of more than
// kMaxDistanceGridNodes nodes.
std::unique_ptr<ObjectShape> makeDistanceGridShape(std::shared_ptr<const ObjectShape> model, double spacing_m,
                                                   double margin_m);

inline constexpr long long kMaxDistanceGridNodes = 64LL * 1000 * 1000;  // 256 MB of floats

}  // namespace hoi
