#pragma once
// The passes of video-based rendering (issue 10, paper §5.2) after the rig's deformation and the
// raster pass over the deformed proxy (triangle ids and barycentrics in the output view):
//   vbr.cross_project  per part, the warp field where the proxy covers: output pixel → the same
//                      surface point in the part's retrieved keyframe, with the part's mask
//   (vbr.extend.*      field_extension.h: the fields extended to the whole image)
//   vbr.composite      each part's keyframe warped by its field, the parts blended by their masks,
//                      composited over the background plate
//   vbr.baseline       paper Fig. 10's baseline: the proxy with its fused vertex colours
// Formulas in the shaders' headers (glsl/vbr/*.comp); CPU reference: vbr_reference.h.
// Images travel as buffers of packed RGBA8 words (R in the low byte, engine/util/pixel_packing.h).
#include <array>
#include <cstdint>

#include "common/vbr_interface.h"
#include "engine/graph/frame_graph.h"

namespace headon::vbr {

inline constexpr uint32_t part_count = HEADON_VBR_PARTS;

struct ImageSize {
    uint32_t width = 0, height = 0;
    size_t pixels() const { return size_t(width) * height; }
};

// The raster pass's targets that locate the proxy under each output pixel.
struct ProxyCoverage {
    graph::ImageHandle triangle_id, barycentric;
};

// The proxy's per-vertex data the passes read (vec4 per vertex unless said).
struct ProxyData {
    graph::BufferHandle triangles;  // uvec4: a, b, c, unused
    graph::BufferHandle rest;       // xyz proxy space
    graph::BufferHandle weights;    // xyz skin weights torso, neck, head
    graph::BufferHandle masks;      // xyz feathering masks body, neck, head
    graph::BufferHandle colours;    // one packed RGBA8 word per vertex (the baseline only)
};

// part_count layers of size.pixels() vec4s: (dx, dy, mask, 1) where covered, 0 elsewhere.
graph::BufferHandle add_cross_projection(graph::FrameGraph& graph, const ProxyCoverage& coverage, const ProxyData& proxy,
                                         const shader::VbrKeyframePoses& poses, ImageSize size);

// `field`: the extended fields; `keyframes[p]`: part p's retrieved keyframe (alpha in A);
// returns the output frame (alpha 255).
graph::BufferHandle add_composite(graph::FrameGraph& graph, graph::BufferHandle field,
                                  const std::array<graph::BufferHandle, part_count>& keyframes,
                                  graph::BufferHandle background, ImageSize size);

graph::BufferHandle add_baseline(graph::FrameGraph& graph, const ProxyCoverage& coverage, const ProxyData& proxy,
                                 graph::BufferHandle background, ImageSize size);

}  // namespace headon::vbr
