#pragma once
// A picture a person can open to judge the torso track: the proxy, drawn at the tracked pose, tinted
// over the frame with its outline (as the paper's Fig. 7 draws the tracked torso). Over the colour
// image when it is registered to depth, else over the frame's depth shown in grey (Biwi's colour
// camera is another camera, and its extrinsics are unknown).
#include <filesystem>

#include "engine/io/rgbd_source.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::body {

Image<glm::u8vec3> torso_overlay(const io::RgbdSourceFrame& frame, const Image<float>& drawn_depth_m, bool color_registered);

// JPEG (quality 85), or PNG when the path ends in .png, written atomically. Errors name the file.
Result<void> write_torso_overlay(const std::filesystem::path& path, const io::RgbdSourceFrame& frame,
                                 const Image<float>& drawn_depth_m, bool color_registered);

}  // namespace headon::body
