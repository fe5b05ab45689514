#include "compute/gaze/pupil_pass.h"

#include <algorithm>

#include "compute/common/pass_helpers.h"

namespace headon::gaze {

using namespace graph;

PupilSearch add_pupil_search(FrameGraph& graph, BufferHandle color_rgba, uint32_t width, uint32_t height,
                             const PupilRegions& regions) {
    const BufferHandle region_buffer = graph.upload_new_buffer("gaze.regions", regions.eyes.data(), sizeof(regions.eyes));
    const shader::PupilScorePush push{width, height, regions.candidates, 0};
    const gpu::ComputePipeline* score_pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("gaze/pupil_score", 3, sizeof(push)));
    const gpu::ComputePipeline* select_pipeline = graph.compute_pipeline(passes::storage_buffers_pipeline("gaze/pupil_select", 3, 0));

    struct Score {
        BufferHandle colour, regions, scores;
    };
    const uint32_t candidates = std::max(regions.candidates, 1u);
    const Score& score = graph.add_pass<Score>(
        "gaze.pupil_score", PassKind::compute,
        [&](PassBuilder& b, Score& d) {
            d.colour = b.read(color_rgba);
            d.regions = b.read(region_buffer);
            d.scores = b.write(b.create_buffer({.size = candidates * 4ull, .name = "gaze.scores"}));
        },
        [score_pipeline, push](const Score& d, PassContext& ctx) {
            ctx.dispatch(score_pipeline, {d.colour, d.regions, d.scores}, push, {(push.candidates + 63) / 64, 1, 1});
        });
    struct Select {
        BufferHandle regions, scores, results;
    };
    const Select& select = graph.add_pass<Select>(
        "gaze.pupil_select", PassKind::compute,
        [&](PassBuilder& b, Select& d) {
            d.regions = b.read(region_buffer);
            d.scores = b.read(score.scores);
            d.results = b.write(b.create_buffer({.size = sizeof(shader::PupilResult) * kEyes, .name = "gaze.pupils"}));
        },
        [select_pipeline](const Select& d, PassContext& ctx) {
            ctx.dispatch(select_pipeline, {d.regions, d.scores, d.results}, nullptr, 0, {uint32_t(kEyes), 1, 1});
        });
    return {score.scores, select.results};
}

PupilSearch add_pupil_search(FrameGraph& graph, ImageHandle color, uint32_t width, uint32_t height, const PupilRegions& regions) {
    return add_pupil_search(graph, graph.copy_image_to_new_buffer("gaze.colour_words", color), width, height, regions);
}

}  // namespace headon::gaze
