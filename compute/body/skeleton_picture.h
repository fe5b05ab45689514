#pragma once
// A picture of the skeleton and the skinning a person can open: the proxy ray-cast into a frame
// (the frontal one), its skinning weights in false colour (torso red, neck green, head blue),
// shaded by the normal and blended over the image; the joints as white discs joined by the bones,
// and, when known, the studio's true joints as yellow rings.
#include <optional>

#include <glm/glm.hpp>

#include "engine/io/mesh_file.h"
#include "engine/io/rig_types.h"
#include "engine/util/camera.h"
#include "engine/util/image.h"

namespace headon::body {

Image<glm::u8vec3> skeleton_picture(const Image<glm::u8vec3>& frame, const io::TriangleMesh& proxy,
                                    const io::SkinWeights& weights, const io::Skeleton& skeleton,
                                    const std::optional<io::Skeleton>& truth, const Intrinsics& intrinsics,
                                    const glm::dmat4& camera_from_proxy);

}  // namespace headon::body
