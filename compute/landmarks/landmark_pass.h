#pragma once
// Landmarks as a host pass of the frame graph: the colour is copied into host-visible memory (a
// transfer pass), then a host pass — which splits the submission, so it sees the copy — runs the
// tracker on it and leaves this frame's face in `out`. Passes recorded after it run in the next
// submission, so a later stage (landmark lifting, the face fit) can upload what it found.
#include <optional>
#include <string>

#include "compute/landmarks/landmark_tracker.h"
#include "engine/graph/frame_graph.h"

namespace headon::landmarks {

struct LandmarkPassOutput {
    std::optional<TrackedFace> face;  // nullopt: no face this frame
    double host_ms = 0;               // the tracker's time (search or track) inside the host pass
};

struct LandmarkPassParams {
    uint32_t width = 0, height = 0;  // the colour image's size
    std::string name = "landmarks";  // prefix of the passes' and resources' names
};

// `color_rgba`: width·height RGBA8 words (engine/util/pixel_packing.h), as depth::add_frame_upload
// gives them in DepthInput::color_rgba. `tracker` and `out` must outlive the graph's execute().
void add_landmark_pass(graph::FrameGraph& graph, graph::BufferHandle color_rgba, const LandmarkPassParams& params,
                       LandmarkTracker& tracker, LandmarkPassOutput& out);
// The same from an R8G8B8A8 image (a raster colour target).
void add_landmark_pass(graph::FrameGraph& graph, graph::ImageHandle color, const LandmarkPassParams& params,
                       LandmarkTracker& tracker, LandmarkPassOutput& out);

// What the host pass hands the tracker.
GreyImage grey_from_rgba_words(const uint32_t* words, int width, int height);

}  // namespace headon::landmarks
