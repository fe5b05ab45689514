#include "compute/reenact/mouth_insertion.h"

#include "compute/poisson/poisson_passes.h"

namespace headon::reenact {

using namespace graph;

Result<MouthInsertion> MouthInsertion::create(gpu::Context& context, uint32_t width, uint32_t height,
                                              const MouthInsertionParams& params) {
    MouthInsertion m;
    m.m_params = params;
    m.m_width = width, m.m_height = height;
    auto warm = poisson::WarmStart::create(context, width, height, "reenact.mouth_warm");
    if (!warm) return warm.error();
    m.m_warm = std::move(*warm);
    return m;
}

BufferHandle MouthInsertion::add(FrameGraph& graph, BufferHandle frame_words, BufferHandle source_words, uint32_t source_width,
                                 uint32_t source_height, const LipPolygon& target, const LipPolygon& source) {
    const auto geometry = mouth_warp_geometry(target, source, int(m_width), int(m_height), int(source_width), int(source_height),
                                              m_params.warp);
    if (!geometry) {
        m_warm->forget();
        return frame_words;
    }
    const MouthWarpOutput warp = add_mouth_warp(graph, source_words, *geometry);
    const uint32_t border = m_params.blend.border;
    poisson::PoissonWindow window;
    window.x = geometry->box_x >= border ? geometry->box_x - border : 0;
    window.y = geometry->box_y >= border ? geometry->box_y - border : 0;
    window.width = std::min(m_width, geometry->box_x + geometry->box_w + border) - window.x;
    window.height = std::min(m_height, geometry->box_y + geometry->box_h + border) - window.y;

    poisson::PoissonInputs in{.frame_width = m_width,
                              .frame_height = m_height,
                              .destination = frame_words,
                              .source = warp.warped,
                              .mask = warp.mask,
                              .window = window};
    m_warm->attach(graph, in);
    const poisson::PoissonSolve solve = poisson::add_poisson_solve(graph, in, m_params.blend, "reenact.mouth_blend");
    return poisson::add_poisson_paste(graph, frame_words, solve, in, "reenact.mouth_blend");
}

}  // namespace headon::reenact
