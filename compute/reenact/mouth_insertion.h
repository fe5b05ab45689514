#pragma once
// The source's mouth interior inserted into the output frame (paper §6.2): the warp of
// mouth_warp.h, then a Poisson blend (compute/poisson) with the copied core and the mixed band of
// the warp's mask (Guidance::by_mask): inside the inner lips the source's gradients (its teeth and
// tongue), over the lips the stronger of source and target (the target's lips stay its own), the
// target fixed around. Warm-started from the previous frame's correction while the mouth stays open.
#include <optional>

#include "compute/poisson/poisson_params.h"
#include "compute/poisson/poisson_warm_start.h"
#include "compute/reenact/mouth_warp.h"
#include "engine/gpu/context.h"
#include "engine/graph/frame_graph.h"

namespace headon::reenact {

struct MouthInsertionParams {
    MouthWarpParams warp;
    poisson::PoissonParams blend{.guidance = poisson::Guidance::by_mask};
};

class MouthInsertion {
public:
    // Errors: a failed allocation.
    static Result<MouthInsertion> create(gpu::Context& context, uint32_t width, uint32_t height,
                                         const MouthInsertionParams& params = {});

    // Adds the passes that insert the mouth into `frame_words` (RGBA8, the output's size; returns its
    // next version), or returns it unchanged when the target's mouth is closed (then the next frame
    // starts cold). `source_words`: the source frame (RGBA8, source_width × source_height).
    graph::BufferHandle add(graph::FrameGraph& graph, graph::BufferHandle frame_words, graph::BufferHandle source_words,
                            uint32_t source_width, uint32_t source_height, const LipPolygon& target, const LipPolygon& source);

    // A frame with no mouth to insert (no source landmarks): the next one starts cold.
    void skip() { m_warm->forget(); }
    const MouthInsertionParams& params() const { return m_params; }

private:
    MouthInsertion() = default;
    MouthInsertionParams m_params;
    uint32_t m_width = 0, m_height = 0;
    std::optional<poisson::WarmStart> m_warm;
};

}  // namespace headon::reenact
