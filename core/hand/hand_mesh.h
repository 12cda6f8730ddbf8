#pragma once
// A closed-surface tessellation of a posed sphere-mesh hand, for rendering: an icosphere per
// sphere, the tangent cone frustum of every pill and wedge edge, and the two tangent triangles of
// every wedge. Overlapping pieces render as their union under a z-buffer.
#include "hand/hand_model.h"
#include "geometry/triangle_mesh.h"

namespace hoi {

struct HandSurfaceMesh {
  TriangleMesh mesh;                      // world coordinates
  std::vector<Eigen::Vector3d> normals;   // outward vertex normals
};

HandSurfaceMesh tessellateHand(const HandModel& hand, const PosedHand& posed, int sphere_subdivisions = 2,
                               int ring_segments = 16);

}  // namespace hoi
