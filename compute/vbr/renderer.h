#pragma once
// The target actor re-rendered from its rig (issue 10, paper §5.2), one frame graph and one submit
// per output frame:
//   body.morph, body.skin        the rig deformed to the frame's expression and joint rotations
//   raster.mesh                  the deformed proxy in the output view (the colour camera)
//   vbr.cross_project            per part, the warp field into its retrieved keyframe
//   vbr.extend.*                 the fields extended to the whole image (field_extension.h)
//   vbr.composite                keyframes warped, parts blended, composited over the background
// or, in mesh mode (the baseline of paper Fig. 10), vbr.baseline after raster.mesh. Keyframes are
// retrieved per part on the CPU (keyframe_retrieval.h) and uploaded only when a part's choice
// changes; the rig's constant data is uploaded by the first frame.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "compute/body/deform_passes.h"
#include "compute/common/persistent_buffer.h"
#include "compute/vbr/keyframe_retrieval.h"
#include "engine/graph/transient_pool.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/image.h"

namespace headon::vbr {

enum class RenderMode { video, mesh };

struct RendererParams {
    RetrievalParams retrieval;
};

struct RenderedFrame {
    Image<glm::u8vec3> colour;
    std::array<size_t, part_count> keyframes{};  // video mode: the rig keyframe each part used
    graph::Profile profile;
    // Only when asked for (benchmarks, debugging): the cross-projected field before its extension
    // (vbr_passes.h layout) and the three keyframes the parts read (packed RGBA8, alpha in A).
    std::vector<glm::vec4> field;
    std::array<std::vector<uint32_t>, part_count> keyframe_words;
    // Only when asked for: the deformed proxy's depth in the output camera, millimetres (0: not
    // covered), as an RGB-D sensor at the output camera would see the target (re-tracking the
    // output in `headon eval reenact`).
    Image<uint16_t> depth_mm;
};

// Passes a caller adds on the rendered frame (RGBA8 words, the colour camera's size) in the same
// graph, before it is read back (the reenactment's mouth and eye insertion); returns its next version.
using FramePasses = std::function<graph::BufferHandle(graph::FrameGraph& graph, graph::BufferHandle frame_words)>;

class Renderer {
public:
    // Errors name the rig's file: no keyframes, a missing body/neck/head mask, a background plate of
    // another size than the colour camera.
    static Result<std::unique_ptr<Renderer>> create(gpu::Context& context, const io::RigBundle& rig,
                                                    const RendererParams& params = {});
    // Errors: a keyframe that cannot be read (named), the mesh mode for a proxy without vertex
    // colours, the graph failing.
    Result<RenderedFrame> render(graph::TransientPool& pool, const body::RigPose& pose, RenderMode mode,
                                 bool with_field = false, bool with_depth = false, const FramePasses& post = {});
    const io::RigBundle& rig() const { return m_rig; }

private:
    Renderer(gpu::Context& context, const io::RigBundle& rig, body::RigGpu deform, const RendererParams& params);
    Result<std::array<graph::BufferHandle, part_count>> import_keyframes(graph::FrameGraph& graph,
                                                                          const std::array<size_t, part_count>& wanted);

    gpu::Context* m_context;
    io::RigBundle m_rig;
    body::RigGpu m_deform;
    std::optional<passes::PersistentBuffer> m_triangles, m_masks, m_colours, m_background;
    std::array<std::optional<passes::PersistentBuffer>, part_count> m_slots;
    std::array<long, part_count> m_slot_keyframe{-1, -1, -1};
    KeyframeRetrieval m_retrieval;
};

}  // namespace headon::vbr
