#pragma once
// The camera a source is tracked in, shared by `headon track` and `headon reenact`: the depth
// camera of a registered RGB-D sequence; the colour camera in RGB-only mode (asked for, or a source
// without depth) — and, for a video that says nothing about its lens, a webcam's ~60° horizontal
// field of view (the pose's distance scales with the focal length; the landmark figures do not).
#include <string>

#include "engine/io/sequence.h"
#include "engine/util/camera.h"
#include "engine/util/result.h"

namespace headon::cli {

struct SourceCamera {
    Intrinsics camera;
    bool rgb_only = false;
    bool assumed_intrinsics = false;
};

// Errors name the source: no colour, colour and depth that are not one camera (RGB-D mode).
Result<SourceCamera> choose_source_camera(const io::SequenceInfo& info, bool rgb_only_asked, const std::string& name);

// A colour camera of `width` × `height` with a 60° horizontal field of view.
Intrinsics assumed_webcam(int width, int height);

}  // namespace headon::cli
