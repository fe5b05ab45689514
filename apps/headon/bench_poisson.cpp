// `headon bench --poisson [--frames N] [--seed S] [--json FILE]`: the Poisson blend (compute/poisson)
// of a mouth-sized (60×40) and an eye-sized (36×20) region of a 640×480 frame, over N frames whose
// inserted content moves by (1, 0.5) px per frame: per-pass GPU times (median), cold against warm
// start, the V-cycles each needs to bring the residual below 0.01 levels, plain Jacobi's sweeps for
// the same (the double reference, the same arithmetic), and in the same run on the same inputs
// OpenCV's seamlessClone (MIXED_CLONE, or NORMAL_CLONE for the source-gradient eye) as a ratio, with
// the difference between its output and ours. A benchmark, not a test: on lavapipe only ratios count.
#include <chrono>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/photo.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "compute/poisson/poisson_blender.h"
#include "compute/poisson/poisson_passes.h"
#include "compute/poisson/poisson_reference.h"
#include "compute/poisson/poisson_scene.h"
#include "engine/io/atomic_file.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr double kTargetResidual = 0.01;  // levels
const char* kPassKinds[] = {"poisson.setup", "poisson.sweep", "poisson.shared_sweeps", "poisson.restrict", "poisson.prolong", "poisson.words",
                            "poisson.keep"};

struct RegionCase {
    std::string name;
    poisson::SceneSpec spec;
    poisson::Guidance guidance;
    int opencv_flag;
};

struct Timings {
    std::map<std::string, std::vector<double>> kind_ms;  // per pass kind, per frame
    std::vector<double> solve_ms, wall_ms, residual, exact_error;
};

void add_profile(Timings& t, const graph::Profile& profile);

double solve_ms(const graph::Profile& profile);

void add_profile(Timings& t, const graph::Profile& profile) {
    double solve = 0;
    for (const char* kind : kPassKinds) {
        const double ms = profile.stage_ms(kind);
        t.kind_ms[kind].push_back(ms);
        solve += ms;
    }
    t.solve_ms.push_back(solve);
}

poisson::SceneSpec frame_spec(const RegionCase& c, int frame) {
    poisson::SceneSpec s = c.spec;
    s.content_shift = {1.0 * frame, 0.5 * frame};
    return s;
}

// Residual and max |Δ| to the exact solution of one blend's float solution.
std::pair<double, double> accuracy(const poisson::BlendScene& scene, const poisson::BlendResult& r, poisson::Guidance g) {
    auto sys = poisson::reference::build_system(scene.destination, scene.source, scene.mask, *r.window, g);
    if (!sys) return {INFINITY, INFINITY};
    const std::vector<glm::dvec3> u(r.solution.begin(), r.solution.end());
    auto exact = poisson::reference::solve_exact(*sys);
    double worst = INFINITY;
    if (exact) {
        worst = 0;
        for (size_t i = 0; i < u.size(); ++i)
            if (sys->level0.system[i].w > 0.0)
                for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(u[i][k] - (*exact)[i][k]));
    }
    return {poisson::reference::max_residual(*sys, u), worst};
}

cv::Mat to_mat(const Image<glm::u8vec3>& image) {
    cv::Mat rgb(image.height, image.width, CV_8UC3, const_cast<glm::u8vec3*>(image.pixels.data()));
    return rgb.clone();
}

struct PeerRun {
    double ms = 0, mean_diff = 0, max_diff = 0;
};

// seamlessClone places the mask's bounding box of `src` centred at p in `dst`: p = the box's
// centre (with its integer halving) puts every source pixel back where it already is. OpenCV 4.6
// erodes the mask by 3 iterations of a 3×3 kernel before it takes the source's gradients (its
// photo/src/seamless_cloning_impl.cpp), solves on the mask's bounding box with the destination's
// gradients outside the eroded mask and the box's edge fixed. `dilate` gives it the mask grown by
// the same 3 px, so that the region it takes the source's gradients from is ours again.
PeerRun opencv_clone(const poisson::BlendScene& scene, const Image<glm::u8vec3>& ours, int flag, bool dilate) {
    const cv::Mat src = to_mat(scene.source), dst = to_mat(scene.destination);
    cv::Mat region(scene.mask.height, scene.mask.width, CV_8UC1);
    for (int y = 0; y < region.rows; ++y)
        for (int x = 0; x < region.cols; ++x) region.at<uint8_t>(y, x) = scene.mask.at(x, y) > 0.0f ? 255 : 0;
    cv::Mat mask = region;
    if (dilate) cv::dilate(region, mask, cv::Mat::ones(3, 3, CV_8UC1), cv::Point(-1, -1), 3);
    const cv::Rect box = cv::boundingRect(mask);
    const cv::Point centre(box.x + box.width / 2, box.y + box.height / 2);
    cv::Mat out;
    const auto start = Clock::now();
    cv::seamlessClone(src, dst, mask, centre, out, flag);
    PeerRun run;
    run.ms = ms_since(start);
    double sum = 0;
    size_t count = 0;
    for (int y = 0; y < region.rows; ++y)
        for (int x = 0; x < region.cols; ++x) {
            if (!region.at<uint8_t>(y, x)) continue;
            const cv::Vec3b theirs = out.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; ++k) {
                const double d = std::abs(double(theirs[k]) - double(ours.at(x, y)[k]));
                sum += d;
                run.max_diff = std::max(run.max_diff, d);
                ++count;
            }
        }
    run.mean_diff = count ? sum / double(count) : 0.0;
    return run;
}

// The fewest V-cycles (1 … 12) that bring the next frame's residual below the target, cold and warm
// (warm: frame 0 blended with the defaults first), and the GPU time of that solve (median of 3).
struct ToTarget {
    int cycles[2] = {-1, -1};
    double solve_ms[2] = {0, 0};
};

double solve_ms(const graph::Profile& profile) {
    double ms = 0;
    for (const char* kind : kPassKinds) ms += profile.stage_ms(kind);
    return ms;
}

Result<ToTarget> cycles_to_target(gpu::Context& gpu, graph::TransientPool& pool, const RegionCase& c) {
    const poisson::BlendScene first = poisson::make_blend_scene(frame_spec(c, 0));
    const poisson::BlendScene next = poisson::make_blend_scene(frame_spec(c, 1));
    ToTarget result;
    int* found = result.cycles;
    for (int warm = 0; warm < 2; ++warm)
        for (uint32_t cycles = 1; cycles <= 12 && found[warm] < 0; ++cycles) {
            auto blender = poisson::PoissonBlender::create(gpu, {.guidance = c.guidance}, warm != 0);
            if (!blender) return blender.error();
            std::vector<double> times;
            bool reached = false;
            for (int repeat = 0; repeat < 3; ++repeat) {
                (*blender)->reset();
                if (warm) {
                    (*blender)->set_params({.guidance = c.guidance});
                    if (auto ok = (*blender)->blend(pool, first.destination, first.source, first.mask); !ok) return ok.error();
                }
                (*blender)->set_params({.guidance = c.guidance, .cycles = cycles});
                auto out = (*blender)->blend_detailed(pool, next.destination, next.source, next.mask);
                if (!out) return out.error();
                reached = accuracy(next, *out, c.guidance).first < kTargetResidual;
                times.push_back(solve_ms(out->profile));
            }
            if (reached) {
                found[warm] = int(cycles);
                result.solve_ms[warm] = median(times);
            }
        }
    return result;
}

// Plain Jacobi (ω = 0.8, no coarse level) in the double reference from a cold start: the sweeps to
// reach the target, doubling then bisecting, up to 2^16.
int jacobi_sweeps_to_target(const RegionCase& c) {
    const poisson::BlendScene scene = poisson::make_blend_scene(frame_spec(c, 1));
    auto window = poisson::region_window(scene.mask, poisson::PoissonParams{}.border);
    auto sys = poisson::reference::build_system(scene.destination, scene.source, scene.mask, *window, c.guidance);
    if (!sys) return -1;
    poisson::reference::Level level = sys->level0;
    int sweeps = 0;
    while (sweeps < (1 << 16)) {
        level = poisson::reference::jacobi_sweep(level, 0.8);
        ++sweeps;
        if ((sweeps & 15) == 0 && poisson::reference::max_residual(*sys, level.u) < kTargetResidual) return sweeps;
    }
    return -1;
}

}  // namespace

int run_bench_poisson(Args& args) {
    auto json_path = args.value("--json");
    const int frame_count = args.integer("--frames", 12, 3, 100'000);
    const int seed = args.integer("--seed", 1, 1, 1'000'000);
    auto gpu = open_gpu(args, "bench");
    if (!args.finish("bench")) return 2;
    if (!gpu) return 1;
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon bench --poisson: %s\n", reason.c_str());
        return 1;
    };
    const std::vector<RegionCase> cases = {
        {"mouth", poisson::SceneSpec{.seed = uint32_t(seed)}, poisson::Guidance::mixed, cv::MIXED_CLONE},
        {"eye", poisson::eye_scene_spec(uint32_t(seed)), poisson::Guidance::source, cv::NORMAL_CLONE},
    };
    graph::TransientPool pool(*gpu);
    nlohmann::json json_cases = nlohmann::json::array();
    const poisson::PoissonParams defaults{};
    std::printf("Poisson blend in a 640×480 frame, %d frames (content moving (1, 0.5) px per frame), median ms; "
                "schedule: %u V-cycles of %u+%u sweeps, %u at the coarsest level\n",
                frame_count, defaults.cycles, defaults.pre_sweeps, defaults.post_sweeps, defaults.coarsest_sweeps);
    for (const RegionCase& c : cases) {
        Timings cold, warm;
        std::vector<double> peer_ms, peer_mean, peer_max, grown_mean, grown_max, grown_ms;
        auto cold_blender = poisson::PoissonBlender::create(*gpu, {.guidance = c.guidance}, false);
        auto warm_blender = poisson::PoissonBlender::create(*gpu, {.guidance = c.guidance}, true);
        if (!cold_blender || !warm_blender) return fail("blender");
        poisson::PoissonWindow window;
        for (int i = 0; i < frame_count; ++i) {
            const poisson::BlendScene scene = poisson::make_blend_scene(frame_spec(c, i));
            for (int w = 0; w < 2; ++w) {
                auto& blender = w ? *warm_blender : *cold_blender;
                const auto start = Clock::now();
                auto out = blender->blend_detailed(pool, scene.destination, scene.source, scene.mask);
                const double wall = ms_since(start);
                if (!out) return fail(out.error().reason);
                window = *out->window;
                if (i == 0) continue;  // pipelines, pools and (warm) the first correction
                Timings& t = w ? warm : cold;
                add_profile(t, out->profile);
                t.wall_ms.push_back(wall);
                const auto [residual, error] = accuracy(scene, *out, c.guidance);
                t.residual.push_back(residual);
                t.exact_error.push_back(error);
                if (w == 0) {
                    const PeerRun peer = opencv_clone(scene, out->image, c.opencv_flag, false);
                    peer_ms.push_back(peer.ms);
                    peer_mean.push_back(peer.mean_diff);
                    peer_max.push_back(peer.max_diff);
                    const PeerRun grown = opencv_clone(scene, out->image, c.opencv_flag, true);
                    grown_ms.push_back(grown.ms);
                    grown_mean.push_back(grown.mean_diff);
                    grown_max.push_back(grown.max_diff);
                }
            }
        }
        auto target = cycles_to_target(*gpu, pool, c);
        if (!target) return fail(target.error().reason);
        const int jacobi = jacobi_sweeps_to_target(c);
        const poisson::ScheduleCost cost = poisson::schedule_cost({window.width, window.height}, defaults);
        const double ours = median(cold.solve_ms), peer = median(peer_ms);
        std::printf("\n%s (%s gradients): window %u×%u, %zu levels, %u passes, %u level-0 sweeps (%.1f equivalent)\n",
                    c.name.c_str(), c.guidance == poisson::Guidance::mixed ? "mixed" : "source", window.width,
                    window.height, poisson::poisson_levels({window.width, window.height}, 0).size(), cost.passes,
                    cost.level0_sweeps, cost.equivalent_sweeps);
        std::printf("  %-22s %10s %10s\n", "pass (GPU timestamps)", "cold", "warm");
        nlohmann::json kinds = nlohmann::json::object();
        for (const char* kind : kPassKinds) {
            std::printf("  %-22s %10.3f %10.3f\n", kind, median(cold.kind_ms[kind]), median(warm.kind_ms[kind]));
            kinds[kind] = {{"cold", median(cold.kind_ms[kind])}, {"warm", median(warm.kind_ms[kind])}};
        }
        std::printf("  %-22s %10.3f %10.3f\n", "solve (GPU)", median(cold.solve_ms), median(warm.solve_ms));
        std::printf("  %-22s %10.3f %10.3f\n", "blend() wall", median(cold.wall_ms), median(warm.wall_ms));
        std::printf("  %-22s %10.2g %10.2g\n", "residual (levels)", median(cold.residual), median(warm.residual));
        std::printf("  %-22s %10.2g %10.2g\n", "max |Δ exact| (levels)", median(cold.exact_error), median(warm.exact_error));
        std::printf("  V-cycles to residual < %.2g on the next frame: cold %d (%.3f ms GPU), warm %d (%.3f ms GPU); "
                    "plain Jacobi (reference): %d sweeps\n",
                    kTargetResidual, target->cycles[0], target->solve_ms[0], target->cycles[1], target->solve_ms[1], jacobi);
        std::printf("  OpenCV seamlessClone (%s, %d threads): %.3f ms; ours (GPU solve, default schedule) / OpenCV = %.2f, "
                    "warm at its cycles / OpenCV = %.2f\n",
                    c.opencv_flag == cv::MIXED_CLONE ? "MIXED_CLONE" : "NORMAL_CLONE", cv::getNumThreads(), peer,
                    ours / peer, target->solve_ms[1] / peer);
        std::printf("  |ours − OpenCV| inside the mask: mean %.2f, max %.0f levels (OpenCV given the mask grown by its own "
                    "3 px erosion: mean %.2f, max %.0f, %.3f ms)\n",
                    median(peer_mean), median(peer_max), median(grown_mean), median(grown_max), median(grown_ms));
        json_cases.push_back({{"region", c.name},
                              {"window", {window.width, window.height}},
                              {"passes", cost.passes},
                              {"pass_ms", kinds},
                              {"solve_ms", {{"cold", median(cold.solve_ms)}, {"warm", median(warm.solve_ms)}}},
                              {"wall_ms", {{"cold", median(cold.wall_ms)}, {"warm", median(warm.wall_ms)}}},
                              {"residual", {{"cold", median(cold.residual)}, {"warm", median(warm.residual)}}},
                              {"exact_error", {{"cold", median(cold.exact_error)}, {"warm", median(warm.exact_error)}}},
                              {"cycles_to_target", {{"cold", target->cycles[0]}, {"warm", target->cycles[1]}}},
                              {"solve_ms_at_target", {{"cold", target->solve_ms[0]}, {"warm", target->solve_ms[1]}}},
                              {"jacobi_sweeps_to_target", jacobi},
                              {"opencv_ms", peer},
                              {"ratio", ours / peer},
                              {"opencv_mean_diff", median(peer_mean)},
                              {"opencv_max_diff", median(peer_max)},
                              {"opencv_grown_mean_diff", median(grown_mean)},
                              {"opencv_grown_max_diff", median(grown_max)}});
    }
    if (json_path) {
        const nlohmann::json json = {{"frames", frame_count}, {"target_residual", kTargetResidual},
                                     {"cases", json_cases}, {"device", gpu->info().name},
                                     {"opencv_threads", cv::getNumThreads()}};
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    }
    return 0;
}

}  // namespace headon::cli
