#include "compute/poisson/poisson_blender.h"

#include <cmath>
#include <cstring>
#include <string>

#include "compute/common/gpu_run.h"
#include "compute/poisson/poisson_passes.h"
#include "engine/util/pixel_packing.h"

namespace headon::poisson {

Result<void> check_params(const PoissonParams& p) {
    if (p.cycles == 0) return make_error("poisson: cycles must be at least 1");
    if (p.border == 0) return make_error("poisson: border must be at least 1 (the fixed boundary)");
    if (!(p.omega > 0.0f && p.omega <= 1.0f)) return make_error("poisson: omega must lie in (0, 1], got " + std::to_string(p.omega));
    if (p.coarsest_sweeps == 0) return make_error("poisson: coarsest_sweeps must be at least 1");
    return {};
}

Result<std::unique_ptr<PoissonBlender>> PoissonBlender::create(gpu::Context& context, const PoissonParams& params,
                                                               bool warm_start) {
    if (auto ok = check_params(params); !ok) return ok.error();
    return std::unique_ptr<PoissonBlender>(new PoissonBlender(context, params, warm_start));
}

Result<Image<glm::u8vec3>> PoissonBlender::blend(graph::TransientPool& pool, const Image<glm::u8vec3>& destination,
                                                 const Image<glm::u8vec3>& source, const Image<float>& mask) {
    auto out = blend_detailed(pool, destination, source, mask);
    if (!out) return out.error();
    return std::move(out->image);
}

Result<BlendResult> PoissonBlender::blend_detailed(graph::TransientPool& pool, const Image<glm::u8vec3>& destination,
                                                   const Image<glm::u8vec3>& source, const Image<float>& mask) {
    if (auto ok = check_params(m_params); !ok) return ok.error();
    if (destination.empty() || destination.width != source.width || destination.height != source.height ||
        destination.width != mask.width || destination.height != mask.height)
        return make_error("poisson: destination " + std::to_string(destination.width) + "×" +
                          std::to_string(destination.height) + ", source " + std::to_string(source.width) + "×" +
                          std::to_string(source.height) + " and mask " + std::to_string(mask.width) + "×" +
                          std::to_string(mask.height) + " must be one non-empty size");
    BlendResult result;
    result.image = destination;
    result.window = region_window(mask, m_params.border);
    if (!result.window) {
        if (m_warm) m_warm->forget();  // nothing solved: the next region starts cold
        return result;
    }
    const uint32_t fw = uint32_t(destination.width), fh = uint32_t(destination.height);
    if (auto ok = check_window(fw, fh, *result.window); !ok) return ok.error();

    if (m_warm_start && (!m_warm || m_warm->frame_width() != fw || m_warm->frame_height() != fh)) {
        auto warm = WarmStart::create(m_context, fw, fh, "poisson.warm");
        if (!warm) return warm.error();
        m_warm = std::move(*warm);
    }

    std::vector<uint32_t> destination_words, source_words, window_words;
    pack_rgba_words(destination, destination_words);
    pack_rgba_words(source, source_words);
    std::vector<glm::vec4> solution;
    graph::FrameGraph graph(&m_context, &pool);
    PoissonInputs in{.frame_width = fw, .frame_height = fh, .window = *result.window};
    in.destination = gpu_run::upload(graph, "poisson.destination", destination_words);
    in.source = gpu_run::upload(graph, "poisson.source", source_words);
    in.mask = gpu_run::upload(graph, "poisson.mask", mask.pixels);
    if (m_warm) result.warm = m_warm->attach(graph, in);
    const PoissonSolve solve = add_poisson_solve(graph, in, m_params);
    gpu_run::read_into(graph, "poisson.readback.words", solve.words, window_words);
    gpu_run::read_into(graph, "poisson.readback.solution", solve.solution, solution);
    if (auto ok = graph.compile(); !ok) {
        if (m_warm) m_warm->reset();
        return ok.error();
    }
    if (auto ok = graph.execute(); !ok) {
        if (m_warm) m_warm->reset();
        return ok.error();
    }
    result.profile = graph.profile();

    const PoissonWindow& w = *result.window;
    if (window_words.size() != w.pixels() || solution.size() != w.pixels())
        return make_error("poisson: the GPU returned " + std::to_string(window_words.size()) + " words for a " +
                          std::to_string(w.pixels()) + "-pixel window");
    result.solution.resize(w.pixels());
    for (uint32_t y = 0; y < w.height; ++y)
        for (uint32_t x = 0; x < w.width; ++x) {
            const size_t i = size_t(y) * w.width + x;
            result.solution[i] = glm::vec3(solution[i]);
            // Fixed window pixels come back as the destination (u = f* there), so all are pasted.
            result.image.at(int(w.x + x), int(w.y + y)) = unpack_rgb(window_words[i]);
        }
    return result;
}

}  // namespace headon::poisson
