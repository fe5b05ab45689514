#include "compute/poisson/poisson_warm_start.h"

namespace headon::poisson {

namespace {
constexpr uint32_t k_serials = 1u << 24;  // floats hold every integer below it exactly
}

Result<WarmStart> WarmStart::create(gpu::Context& context, uint32_t frame_width, uint32_t frame_height, const std::string& name) {
    WarmStart w;
    auto buffer = gpu::Buffer::create(context, {.size = VkDeviceSize(warm_start_values(frame_width, frame_height)) * 16, .name = name});
    if (!buffer) return buffer.error();
    w.m_buffer = std::move(*buffer);
    w.m_name = name;
    w.m_width = frame_width, w.m_height = frame_height;
    return w;
}

bool WarmStart::attach(graph::FrameGraph& graph, PoissonInputs& in) {
    in.warm = graph.import_buffer(m_name, m_buffer);
    if (!m_cleared) {
        struct Fill {
            graph::BufferHandle warm;
        };
        in.warm = graph
                      .add_pass<Fill>(
                          m_name + ".clear", graph::PassKind::transfer,
                          [&](graph::PassBuilder& b, Fill& d) { d.warm = b.write(in.warm, graph::Access::transfer_write); },
                          [](const Fill& d, graph::PassContext& ctx) { ctx.fill_buffer(d.warm, 0xBF800000u); })  // −1.0f: kUnsolved
                      .warm;
        m_cleared = true;
    }
    const bool warm = m_has_previous;
    in.warm_serial_read = warm ? float((m_serial + k_serials - 1) % k_serials) : kNoSerial;
    in.warm_serial_write = float(m_serial);
    m_serial = (m_serial + 1) % k_serials;
    m_has_previous = true;
    return warm;
}

}  // namespace headon::poisson
