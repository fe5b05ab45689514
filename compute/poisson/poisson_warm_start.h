#pragma once
// The warm start a caller of add_poisson_solve keeps from one frame to the next (poisson_passes.h):
// the frame-sized vec4 buffer, filled with kUnsolved by the graph that first uses it (fresh memory
// must match no serial by accident), and the serials that say whether the previous frame's
// corrections may be read. Shared by PoissonBlender and the reenactment's mouth and eye insertion.
#include <cstdint>
#include <string>

#include "compute/poisson/poisson_passes.h"
#include "engine/gpu/context.h"
#include "engine/gpu/resources.h"

namespace headon::poisson {

class WarmStart {
public:
    // Errors: a failed allocation.
    static Result<WarmStart> create(gpu::Context& context, uint32_t frame_width, uint32_t frame_height, const std::string& name);

    // Sets in.warm (imported into `graph`, its first graph also clearing it) and the serials: the
    // solve reads the previous attach's corrections unless forget() came between. Returns whether it
    // does (a warm solve). `graph` must execute before the next attach.
    bool attach(graph::FrameGraph& graph, PoissonInputs& in);
    // The next solve starts cold (nothing solved in between, the region left the frame).
    void forget() { m_has_previous = false; }
    // After a graph that attached failed: the buffer may not have been cleared.
    void reset() {
        m_cleared = false;
        m_has_previous = false;
    }
    uint32_t frame_width() const { return m_width; }
    uint32_t frame_height() const { return m_height; }

private:
    WarmStart() = default;
    gpu::Buffer m_buffer;
    std::string m_name;
    uint32_t m_width = 0, m_height = 0;
    bool m_cleared = false, m_has_previous = false;
    uint32_t m_serial = 0;  // the next write's, modulo 2^24 (exact in float)
};

}  // namespace headon::poisson
