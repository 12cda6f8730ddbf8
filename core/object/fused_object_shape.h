#pragma once
// The fused object model as the physics sees it: the TSDF's extracted surface (Eq. 1) with a
// signed distance that reaches beyond the truncation band (Eq. 3 looks for the surface up to
// physics.max_candidate_distance_m away, where the TSDF itself is clipped).
#include <memory>
#include <string>

#include "object/object_shape.h"

namespace hoi {

// Distance: to the nearest surface vertex (a k-d tree over the mesh); within 1.5 mesh spacings the
// distance to that vertex's tangent plane, so that the field is smooth where contacts are made.
// The sign is the side of that vertex's outward normal. Throws InputError for an empty mesh.
std::unique_ptr<ObjectShape> makeFusedObjectShape(TriangleMesh surface, double mesh_spacing_m, std::string name = "fused");

}  // namespace hoi
