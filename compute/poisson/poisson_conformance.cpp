#include "compute/poisson/poisson_conformance.h"

#include <cmath>
#include <string>

#include "compute/poisson/poisson_blender.h"
#include "compute/poisson/poisson_reference.h"
#include "compute/poisson/poisson_scene.h"

namespace headon::poisson {

namespace {

constexpr double kScheduleTolerance = 1.0 / 1024.0;  // levels
constexpr double kSolveTolerance = 0.5;             // levels
constexpr double kResidualTolerance = 0.01;         // levels

conformance::Check failed(const std::string& name, const std::string& why) {
    return {name, INFINITY, INFINITY, 0, false, "levels", why};
}

conformance::Check compare(const std::string& name, const reference::System& system, const std::vector<glm::vec3>& gpu,
                           const std::vector<glm::dvec3>& expected, double tolerance, const std::string& what) {
    conformance::ErrorStats errors;
    for (size_t i = 0; i < gpu.size(); ++i)
        if (system.level0.system[i].w > 0.0)
            for (int c = 0; c < 3; ++c) errors.add(double(gpu[i][c]) - expected[i][c]);
    return errors.check(name, tolerance, "levels", what + ", " + std::to_string(system.unknowns) + " unknowns");
}

// One scene's checks: the blend on the GPU (warm or cold as the blender has it), the schedule from
// `start` and the exact solution on the CPU.
struct SceneRun {
    reference::System system;
    BlendResult gpu;
};

Result<SceneRun> run_scene(PoissonBlender& blender, graph::TransientPool& pool, const BlendScene& scene) {
    auto gpu = blender.blend_detailed(pool, scene.destination, scene.source, scene.mask);
    if (!gpu) return gpu.error();
    if (!gpu->window) return make_error("poisson: the scene's mask is empty");
    auto system = reference::build_system(scene.destination, scene.source, scene.mask, *gpu->window,
                                          blender.params().guidance);
    if (!system) return system.error();
    return SceneRun{std::move(*system), std::move(*gpu)};
}

void add_checks(std::vector<conformance::Check>& out, const std::string& scene, const SceneRun& run,
                const std::vector<glm::dvec3>& start, const PoissonParams& params, const std::string& what,
                bool with_residual) {
    out.push_back(compare("poisson.schedule." + scene, run.system, run.gpu.solution,
                          reference::run_schedule(run.system, start, params), kScheduleTolerance, what));
    auto exact = reference::solve_exact(run.system);
    if (!exact)
        out.push_back(failed("poisson.solve." + scene, exact.error().reason));
    else
        out.push_back(compare("poisson.solve." + scene, run.system, run.gpu.solution, *exact, kSolveTolerance, what));
    if (with_residual) {
        std::vector<glm::dvec3> u(run.gpu.solution.begin(), run.gpu.solution.end());
        conformance::ErrorStats residual;
        residual.add(reference::max_residual(run.system, u));
        out.push_back(residual.check("poisson.residual." + scene, kResidualTolerance, "levels",
                                     what + ": max |b − A·u| after the schedule"));
    }
}

}  // namespace

std::vector<conformance::Check> check_poisson_kernels(gpu::Context& context, graph::TransientPool& pool, uint32_t seed) {
    std::vector<conformance::Check> checks;
    const PoissonParams mixed{};
    const PoissonParams source{.guidance = Guidance::source};

    // The mouth, cold, then the next frame warm-started from it.
    auto blender = PoissonBlender::create(context, mixed);
    if (!blender) return {failed("poisson.schedule.mouth.mixed", blender.error().reason)};
    SceneSpec mouth{.seed = seed};
    auto first = run_scene(**blender, pool, make_blend_scene(mouth));
    if (!first) return {failed("poisson.schedule.mouth.mixed", first.error().reason)};
    add_checks(checks, "mouth.mixed", *first, first->system.level0.u, mixed, "640×480, mouth 60×40, cold", true);

    mouth.content_shift = {2.0, 1.0};
    auto second = run_scene(**blender, pool, make_blend_scene(mouth));
    if (!second) {
        checks.push_back(failed("poisson.schedule.warm.mouth", second.error().reason));
    } else if (!second->gpu.warm || second->system.window != first->system.window) {
        checks.push_back(failed("poisson.schedule.warm.mouth", "the second call did not start warm in the same window"));
    } else {
        // The correction the GPU kept: its first solution minus the first source, where it solved.
        std::vector<glm::dvec3> correction(first->system.source.size());
        std::vector<bool> valid(correction.size());
        for (size_t i = 0; i < correction.size(); ++i) {
            valid[i] = first->system.level0.system[i].w > 0.0;
            correction[i] = glm::dvec3(first->gpu.solution[i]) - first->system.source[i];
        }
        add_checks(checks, "warm.mouth", *second, reference::warm_start(second->system, correction, valid), mixed,
                   "the next frame, content moved (2, 1) px, warm", false);
    }

    auto eye_blender = PoissonBlender::create(context, source, false);
    auto eye = run_scene(**eye_blender, pool, make_blend_scene(eye_scene_spec(seed)));
    if (!eye)
        checks.push_back(failed("poisson.schedule.eye.source", eye.error().reason));
    else
        add_checks(checks, "eye.source", *eye, eye->system.level0.u, source, "640×480, eye 36×20, source gradients",
                   false);

    const PoissonParams by_mask{.guidance = Guidance::by_mask};
    auto ring_blender = PoissonBlender::create(context, by_mask, false);
    auto ring = run_scene(**ring_blender, pool, make_blend_scene({.transition = 0.3, .seed = seed}));
    if (!ring)
        checks.push_back(failed("poisson.schedule.band.by_mask", ring.error().reason));
    else
        add_checks(checks, "band.by_mask", *ring, ring->system.level0.u, by_mask,
                   "640×480 mouth, copied core, mixed outer 30 % (mask 0.5)", false);

    const SceneSpec edge{.width = 37, .height = 23, .centre = {6.0, 19.0}, .radii = {12.0, 8.0}, .seed = seed + 1};
    auto edge_run = run_scene(**eye_blender, pool, make_blend_scene(edge));
    if (!edge_run)
        checks.push_back(failed("poisson.schedule.edge.source", edge_run.error().reason));
    else
        add_checks(checks, "edge.source", *edge_run, edge_run->system.level0.u, source,
                   "37×23, region cut by the left and bottom edges", false);
    return checks;
}

}  // namespace headon::poisson
