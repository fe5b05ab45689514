#pragma once
// Poisson blending of one region per call, for callers without a frame graph of their own (tests,
// the bench, tools): uploads the frames, runs add_poisson_solve in one submission, reads the
// window back and pastes it into a copy of the destination. It keeps the warm start between calls
// (the previous call's correction, poisson_passes.h) until reset() or a frame of another size.
#include <memory>
#include <optional>

#include <glm/glm.hpp>

#include "compute/poisson/poisson_params.h"
#include "compute/poisson/poisson_warm_start.h"
#include "compute/poisson/poisson_window.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"
#include "engine/graph/frame_graph.h"
#include "engine/graph/transient_pool.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace headon::poisson {

struct BlendResult {
    Image<glm::u8vec3> image;            // the destination with the region blended in
    std::optional<PoissonWindow> window; // none when the mask is empty (image = destination)
    std::vector<glm::vec3> solution;     // per window pixel, levels, before rounding
    bool warm = false;                   // whether the solve started from the previous call's correction
    graph::Profile profile;
};

class PoissonBlender {
public:
    // Errors: parameters that cannot run (no cycle, a border of 0, ω outside (0, 1]).
    static Result<std::unique_ptr<PoissonBlender>> create(gpu::Context& context, const PoissonParams& params,
                                                          bool warm_start = true);

    // destination, source (already in the destination's pixels) and mask (> 0 = blend) of one size.
    // Errors: sizes that differ or are 0, GPU failures.
    Result<Image<glm::u8vec3>> blend(graph::TransientPool& pool, const Image<glm::u8vec3>& destination,
                                     const Image<glm::u8vec3>& source, const Image<float>& mask);
    Result<BlendResult> blend_detailed(graph::TransientPool& pool, const Image<glm::u8vec3>& destination,
                                       const Image<glm::u8vec3>& source, const Image<float>& mask);
    // The next call starts cold.
    void reset() {
        if (m_warm) m_warm->forget();
    }

    const PoissonParams& params() const { return m_params; }
    void set_params(const PoissonParams& params) { m_params = params; }

private:
    PoissonBlender(gpu::Context& context, const PoissonParams& params, bool warm_start)
        : m_context(context), m_params(params), m_warm_start(warm_start) {}
    gpu::Context& m_context;
    PoissonParams m_params;
    bool m_warm_start;
    std::optional<WarmStart> m_warm;  // made on the first call (and for a new frame size)
};

// The parameters a blend can run with (the checks create() makes).
Result<void> check_params(const PoissonParams& params);

}  // namespace headon::poisson
