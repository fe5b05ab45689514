#include "compute/poisson/poisson_passes.h"

#include <cassert>
#include <cmath>
#include <vector>

#include "common/poisson_interface.h"
#include "compute/common/pass_helpers.h"

namespace headon::poisson {

namespace {

using graph::Access;
using graph::BufferHandle;
using graph::PassBuilder;
using graph::PassContext;
using graph::PassKind;

constexpr VkDeviceSize kVec4 = 16;

glm::uvec3 pixel_groups(glm::uvec2 size) { return {(size.x + 7) / 8, (size.y + 7) / 8, 1}; }

VkDeviceSize level_bytes(glm::uvec2 size) { return VkDeviceSize(size.x) * size.y * kVec4; }

bool fits_one_workgroup(glm::uvec2 size) { return size.x * size.y <= HEADON_POISSON_SHARED_PIXELS; }

shader::PoissonFramePush frame_push(const PoissonInputs& in, const PoissonParams& params, float serial) {
    return {in.frame_width,  in.frame_height,  in.window.x, in.window.y, in.window.width, in.window.height,
            uint32_t(params.guidance), serial};
}

// Builds the V-cycles: one object per solve, so the pass names and pipelines are made once.
class Schedule {
public:
    // A level's operator: the system (right-hand side, diagonal) and the couplings.
    struct Operator {
        BufferHandle system, couplings;
    };

    Schedule(graph::FrameGraph& graph, const PoissonParams& params, std::vector<glm::uvec2> levels, std::string name)
        : m_graph(graph), m_params(params), m_levels(std::move(levels)), m_name(std::move(name)) {
        m_sweep = graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/sweep", 4, sizeof(shader::PoissonLevelPush)));
        m_restrict =
            graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/restrict", 6, sizeof(shader::PoissonLevelPush)));
        m_shared_sweeps = graph.compute_pipeline(
            passes::storage_buffers_pipeline("poisson/shared_sweeps", 4, sizeof(shader::PoissonLevelPush)));
        m_prolong =
            graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/prolong", 4, sizeof(shader::PoissonLevelPush)));
    }

    // One V-cycle from level l down: returns the improved iterate of level l.
    BufferHandle cycle(uint32_t l, BufferHandle u, Operator op, uint32_t c) {
        const std::string suffix = ".l" + std::to_string(l) + ".c" + std::to_string(c);
        uint32_t sweep_index = 0;
        // `count` sweeps: one pass for a level that fits a workgroup, else one pass per sweep.
        auto sweeps = [&](uint32_t count, const char* tag) {
            if (count == 0) return;
            if (fits_one_workgroup(m_levels[l])) {
                u = shared_sweeps(l, u, op, count, suffix + "." + tag);
                return;
            }
            for (uint32_t i = 0; i < count; ++i) u = sweep(l, u, op, suffix + "." + std::to_string(sweep_index++));
        };
        if (l + 1 == m_levels.size()) {
            sweeps(m_params.coarsest_sweeps, "coarsest");
            return u;
        }
        sweeps(m_params.pre_sweeps, "pre");
        auto [coarse, coarse_zero] = restrict_residual(l, u, op, suffix);
        const BufferHandle correction = cycle(l + 1, coarse_zero, coarse, c);
        u = prolong(l, correction, u, op.system, suffix);
        sweeps(m_params.post_sweeps, "post");
        return u;
    }

private:
    shader::PoissonLevelPush level_push(uint32_t l) const {
        const glm::uvec2 fine = m_levels[l], coarse = l + 1 < m_levels.size() ? m_levels[l + 1] : fine;
        return {fine.x, fine.y, coarse.x, coarse.y, m_params.omega, 0, 0, 0};
    }

    BufferHandle sweep(uint32_t l, BufferHandle u, Operator op, const std::string& suffix) {
        return sweep_pass(m_name + ".sweep" + suffix, m_sweep, level_push(l), pixel_groups(m_levels[l]), l, u, op);
    }

    // `count` sweeps of a small level in one single-workgroup pass (shared_sweeps.comp).
    BufferHandle shared_sweeps(uint32_t l, BufferHandle u, Operator op, uint32_t count, const std::string& suffix) {
        shader::PoissonLevelPush push = level_push(l);
        push.sweeps = count;
        return sweep_pass(m_name + ".shared_sweeps" + suffix, m_shared_sweeps, push, {1, 1, 1}, l, u, op);
    }

    // The two kinds of sweep pass: u and the level's operator in, the next iterate out.
    BufferHandle sweep_pass(const std::string& pass, const gpu::ComputePipeline* pipeline, const shader::PoissonLevelPush& push,
                            glm::uvec3 groups, uint32_t l, BufferHandle u, Operator op) {
        struct Data {
            BufferHandle u, system, couplings, next;
        };
        return m_graph
            .add_pass<Data>(
                pass, PassKind::compute,
                [&](PassBuilder& b, Data& d) {
                    d.u = b.read(u);
                    d.system = b.read(op.system);
                    d.couplings = b.read(op.couplings);
                    d.next = b.write(b.create_buffer({.size = level_bytes(m_levels[l]), .name = pass}));
                },
                [pipeline, push, groups](const Data& d, PassContext& ctx) {
                    ctx.dispatch(pipeline, {d.u, d.system, d.couplings, d.next}, push, groups);
                })
            .next;
    }

    std::pair<Operator, BufferHandle> restrict_residual(uint32_t l, BufferHandle u, Operator op, const std::string& suffix) {
        struct Data {
            BufferHandle u, system, couplings, coarse_system, coarse_couplings, coarse_u;
        };
        const std::string pass = m_name + ".restrict" + suffix;
        const VkDeviceSize bytes = level_bytes(m_levels[l + 1]);
        const Data& data = m_graph.add_pass<Data>(
            pass, PassKind::compute,
            [&](PassBuilder& b, Data& d) {
                d.u = b.read(u);
                d.system = b.read(op.system);
                d.couplings = b.read(op.couplings);
                d.coarse_system = b.write(b.create_buffer({.size = bytes, .name = pass + ".system"}));
                d.coarse_couplings = b.write(b.create_buffer({.size = bytes, .name = pass + ".couplings"}));
                d.coarse_u = b.write(b.create_buffer({.size = bytes, .name = pass + ".zero"}));
            },
            [pipeline = m_restrict, push = level_push(l), groups = pixel_groups(m_levels[l + 1])](const Data& d,
                                                                                                  PassContext& ctx) {
                ctx.dispatch(pipeline, {d.u, d.system, d.couplings, d.coarse_system, d.coarse_couplings, d.coarse_u},
                             push, groups);
            });
        return {Operator{data.coarse_system, data.coarse_couplings}, data.coarse_u};
    }

    BufferHandle prolong(uint32_t l, BufferHandle correction, BufferHandle u, BufferHandle system,
                         const std::string& suffix) {
        struct Data {
            BufferHandle correction, u, system, next;
        };
        const std::string pass = m_name + ".prolong" + suffix;
        return m_graph
            .add_pass<Data>(
                pass, PassKind::compute,
                [&](PassBuilder& b, Data& d) {
                    d.correction = b.read(correction);
                    d.u = b.read(u);
                    d.system = b.read(system);
                    d.next = b.write(b.create_buffer({.size = level_bytes(m_levels[l]), .name = pass}));
                },
                [pipeline = m_prolong, push = level_push(l), groups = pixel_groups(m_levels[l])](const Data& d,
                                                                                                 PassContext& ctx) {
                    ctx.dispatch(pipeline, {d.correction, d.u, d.system, d.next}, push, groups);
                })
            .next;
    }

    graph::FrameGraph& m_graph;
    const PoissonParams& m_params;
    std::vector<glm::uvec2> m_levels;
    std::string m_name;
    const gpu::ComputePipeline *m_sweep, *m_restrict, *m_shared_sweeps, *m_prolong;
};

}  // namespace

PoissonSolve add_poisson_solve(graph::FrameGraph& graph, const PoissonInputs& in, const PoissonParams& params,
                               const std::string& name) {
    assert(check_window(in.frame_width, in.frame_height, in.window).ok());
    const glm::uvec2 size(in.window.width, in.window.height);
    const bool warm = in.warm.valid();
    PoissonSolve out;

    struct Setup {
        BufferHandle destination, source, mask, warm, system, start, couplings;
    };
    const shader::PoissonFramePush setup_push = frame_push(in, params, in.warm_serial_read);
    const gpu::ComputePipeline* setup_pipeline = graph.compute_pipeline(
        passes::storage_buffers_pipeline(warm ? "poisson/setup_warm" : "poisson/setup_cold", warm ? 7 : 6, sizeof(setup_push)));
    const Setup& setup = graph.add_pass<Setup>(
        name + ".setup", PassKind::compute,
        [&](PassBuilder& b, Setup& d) {
            d.destination = b.read(in.destination);
            d.source = b.read(in.source);
            d.mask = b.read(in.mask);
            if (warm) d.warm = b.read(in.warm);
            d.system = b.write(b.create_buffer({.size = level_bytes(size), .name = name + ".system"}));
            d.start = b.write(b.create_buffer({.size = level_bytes(size), .name = name + ".start"}));
            d.couplings = b.write(b.create_buffer({.size = level_bytes(size), .name = name + ".couplings"}));
        },
        [setup_pipeline, setup_push, warm, groups = pixel_groups(size)](const Setup& d, PassContext& ctx) {
            if (warm)
                ctx.dispatch(setup_pipeline, {d.destination, d.source, d.mask, d.system, d.start, d.couplings, d.warm},
                             setup_push, groups);
            else
                ctx.dispatch(setup_pipeline, {d.destination, d.source, d.mask, d.system, d.start, d.couplings}, setup_push,
                             groups);
        });
    out.system = setup.system;
    out.couplings = setup.couplings;

    Schedule schedule(graph, params, poisson_levels(size, params.max_levels), name);
    BufferHandle u = setup.start;
    for (uint32_t c = 0; c < params.cycles; ++c) u = schedule.cycle(0, u, {out.system, out.couplings}, c);
    out.solution = u;

    struct Words {
        BufferHandle u, words;
    };
    const shader::PoissonLevelPush words_push{size.x, size.y, size.x, size.y, 0.0f, 0, 0, 0};
    const gpu::ComputePipeline* words_pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/words", 2, sizeof(words_push)));
    out.words = graph
                    .add_pass<Words>(
                        name + ".words", PassKind::compute,
                        [&](PassBuilder& b, Words& d) {
                            d.u = b.read(out.solution);
                            d.words = b.write(b.create_buffer({.size = VkDeviceSize(size.x) * size.y * 4, .name = name + ".words"}));
                        },
                        [words_pipeline, words_push, groups = pixel_groups(size)](const Words& d, PassContext& ctx) {
                            ctx.dispatch(words_pipeline, {d.u, d.words}, words_push, groups);
                        })
                    .words;

    if (warm) {
        struct Keep {
            BufferHandle u, system, source, warm;
        };
        const shader::PoissonFramePush keep_push = frame_push(in, params, in.warm_serial_write);
        const gpu::ComputePipeline* keep_pipeline =
            graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/keep", 4, sizeof(keep_push)));
        out.warm = graph
                       .add_pass<Keep>(
                           name + ".keep", PassKind::compute,
                           [&](PassBuilder& b, Keep& d) {
                               d.u = b.read(out.solution);
                               d.system = b.read(out.system);
                               d.source = b.read(in.source);
                               d.warm = b.write(in.warm, Access::storage_read_write);
                           },
                           [keep_pipeline, keep_push, groups = pixel_groups(size)](const Keep& d, PassContext& ctx) {
                               ctx.dispatch(keep_pipeline, {d.u, d.system, d.source, d.warm}, keep_push, groups);
                           })
                       .warm;
    }
    return out;
}

BufferHandle add_poisson_paste(graph::FrameGraph& graph, BufferHandle frame_words, const PoissonSolve& solve,
                               const PoissonInputs& in, const std::string& name) {
    struct Paste {
        BufferHandle words, system, frame;
    };
    const shader::PoissonFramePush push = frame_push(in, PoissonParams{}, 0.0f);
    const gpu::ComputePipeline* pipeline =
        graph.compute_pipeline(passes::storage_buffers_pipeline("poisson/paste", 3, sizeof(push)));
    return graph
        .add_pass<Paste>(
            name + ".paste", PassKind::compute,
            [&](PassBuilder& b, Paste& d) {
                d.words = b.read(solve.words);
                d.system = b.read(solve.system);
                d.frame = b.write(frame_words, Access::storage_read_write);
            },
            [pipeline, push, groups = pixel_groups({in.window.width, in.window.height})](const Paste& d, PassContext& ctx) {
                ctx.dispatch(pipeline, {d.words, d.system, d.frame}, push, groups);
            })
        .frame;
}

ScheduleCost schedule_cost(glm::uvec2 window, const PoissonParams& params) {
    const std::vector<glm::uvec2> levels = poisson_levels(window, params.max_levels);
    ScheduleCost cost;
    cost.passes = 2;  // setup, words
    for (uint32_t l = 0; l < levels.size(); ++l) {
        const bool coarsest = l + 1 == levels.size();
        const uint32_t sweeps = coarsest ? params.coarsest_sweeps : params.pre_sweeps + params.post_sweeps;
        const uint32_t sweep_passes =
            !fits_one_workgroup(levels[l]) ? sweeps
            : coarsest                     ? uint32_t(params.coarsest_sweeps > 0)
                                           : uint32_t(params.pre_sweeps > 0) + uint32_t(params.post_sweeps > 0);
        cost.passes += params.cycles * (sweep_passes + (coarsest ? 0 : 2));
        if (l == 0) cost.level0_sweeps = params.cycles * sweeps;
        cost.equivalent_sweeps += params.cycles * sweeps * std::ldexp(1.0, -2 * int(l));
    }
    return cost;
}

}  // namespace headon::poisson
