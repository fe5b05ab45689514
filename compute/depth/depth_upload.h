#pragma once
// Host images → the byte layouts the depth passes read (engine/util/pixel_packing.h), as new vectors.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "compute/depth/depth_passes.h"
#include "engine/graph/frame_graph.h"
#include "engine/util/image.h"
#include "engine/util/result.h"
#include "engine/util/pixel_packing.h"

namespace headon::depth {

// Two uint16 pixels per 32-bit word, padded to a whole word.
std::vector<uint32_t> pack_depth(const Image<uint16_t>& depth_mm);
// One RGBA8 word per pixel (alpha 255).
std::vector<uint32_t> pack_rgba(const Image<glm::u8vec3>& rgb);

// One frame into the graph as the depth passes' input: checks its size against the camera and
// uploads "<prefix>.raw_depth" and, with `with_color`, "<prefix>.color" (the bytes are copied at
// this call). Errors start with `who`: a depth frame of another size than the camera, a colour
// frame missing or of another size than depth.
Result<DepthInput> add_frame_upload(graph::FrameGraph& graph, const Intrinsics& intrinsics, const Image<uint16_t>& depth_mm,
                                    const Image<glm::u8vec3>* color, bool with_color, const std::string& who,
                                    const std::string& prefix);

}  // namespace headon::depth
