#pragma once
// The pupil search as frame-graph passes, so it can join a frame's graph after the colour upload:
//   gaze.pupil_score   one invocation per candidate centre of both eyes (pupil_score.comp)
//   gaze.pupil_select  one workgroup per eye: best candidate and its sub-pixel refinement
// Its output is two PupilResult records (32 bytes) for one readback per frame.
#include "compute/gaze/pupil_regions.h"
#include "engine/graph/frame_graph.h"

namespace headon::gaze {

struct PupilSearch {
    graph::BufferHandle scores;   // float per candidate (conformance reads it)
    graph::BufferHandle results;  // PupilResult[2], the subject's [left, right] eye
};

// `color_rgba`: width·height RGBA8 words (engine/util/pixel_packing.h), as depth::add_frame_upload
// gives them. `regions` are uploaded by the call (two 96-byte records).
PupilSearch add_pupil_search(graph::FrameGraph& graph, graph::BufferHandle color_rgba, uint32_t width, uint32_t height,
                             const PupilRegions& regions);
// The same from an R8G8B8A8 image (a raster colour target): copied into words first.
PupilSearch add_pupil_search(graph::FrameGraph& graph, graph::ImageHandle color, uint32_t width, uint32_t height,
                             const PupilRegions& regions);

}  // namespace headon::gaze
