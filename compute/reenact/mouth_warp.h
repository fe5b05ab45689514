#pragma once
// The source's mouth interior carried into the output (paper §6.2: "we can copy the mouth interior
// from the source to the target"), before the Poisson blend inserts it. The two inner-lip polygons
// (iBUG 60–67) — the target's, its face model at the transferred expression and rendered head pose
// projected into the output camera, and the source's, dlib's landmarks on the source frame — are
// each enlarged about their centres, so the region's border falls on the lips (where mixed
// gradients keep the target's) rather than inside the teeth; then each output pixel of the
// target's fan of 8 triangles takes the source colour at its barycentric place in the source's fan.
// A piecewise-affine map: it follows the two mouths' shapes whatever the actors' sizes, head poses
// and cameras (the rigid cross-projection through the models would not follow a source's lips
// where its tracked expression is off).
//
//   reenact.mouth_clear   the warped image zeroed (alpha 0: outside the region)
//   reenact.mouth_warp    one invocation per pixel of the target fan's bounding box
#include <array>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "common/reenact_interface.h"
#include "compute/landmarks/face_landmarks.h"
#include "engine/graph/frame_graph.h"

namespace headon::reenact {

using LipPolygon = std::array<glm::dvec2, 8>;  // iBUG 60–67, pixels (+0.5 centres)

inline LipPolygon inner_lips(const landmarks::LandmarkPoints& points) {
    LipPolygon lips;
    for (size_t k = 0; k < lips.size(); ++k) lips[k] = points[60 + k];
    return lips;
}

struct MouthWarpParams {
    double enlarge = 1.25;      // both polygons about their centres (the lips are ~20 % of the mouth's height)
    double min_open_px = 2.0;   // a target mouth less open than this (mean of the 3 lip-pair gaps) is not warped
};

// The pass's geometry, or nullopt when the target's mouth is closed or the fan leaves the output.
std::optional<shader::MouthWarpGeometry> mouth_warp_geometry(const LipPolygon& target, const LipPolygon& source, int width,
                                                         int height, int source_width, int source_height,
                                                         const MouthWarpParams& params = {});

struct MouthWarpOutput {
    graph::BufferHandle warped;  // width × height RGBA8 words: the source's colour, alpha 255 inside the fan
    graph::BufferHandle mask;    // width × height floats: 1 inside the detected inner lips, 0.5 in the enlarged band, 0 outside
};

// `source_words`: the source frame, RGBA8 words (R in the low byte).
MouthWarpOutput add_mouth_warp(graph::FrameGraph& graph, graph::BufferHandle source_words, const shader::MouthWarpGeometry& push);

namespace reference {
// The same in double precision (a pixel exactly on a fan edge may fall to either side: the
// conformance check compares the pixels both call inside and counts the others).
// `mask`, when given, receives the mask as the pass writes it.
std::vector<uint32_t> mouth_warp(const std::vector<uint32_t>& source_words, const shader::MouthWarpGeometry& push,
                                 std::vector<float>* mask = nullptr);
}  // namespace reference

}  // namespace headon::reenact
