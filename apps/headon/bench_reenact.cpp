// `headon bench --reenact --rig RIGDIR --source SEQDIR [--frames N] [--json FILE]`: the paper's
// Table 1 on this device — face tracking (landmarks, the face model's solve, gaze), body tracking
// (the torso), transfer, synthesis (deformation and video-based rendering), compositing (the mouth's
// warp and Poisson blend), their total and the frame rate — as medians over the frames, with the
// GPU time of every pass and the capture-to-output latency (a frame read until its output is back
// on the CPU; + one frame with --smooth). The first 20 frames are skipped: the torso proxy is built
// from them (no ICP yet) and the identity is still being estimated. Not a test: on lavapipe only the
// shares mean anything; the paper's figures (GTX 1080 Ti, 640×480) are printed beside them.
#include <chrono>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "apps/headon/reenact_session.h"
#include "engine/io/atomic_file.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

constexpr size_t k_skipped = 20;

struct Column {
    const char* name;
    double paper_ms;  // Table 1, 640×480 (0: the paper has no such column)
    std::vector<double> ms;
};

}  // namespace

int run_bench_reenact(Args& args) {
    ReenactOptions options;
    if (int bad = read_reenact_options(args, "bench --reenact", options)) return bad;
    auto json_path = args.value("--json");
    auto gpu = open_gpu(args, "bench --reenact");
    if (!args.finish("bench --reenact")) return 2;
    if (!options.rig_dir || !options.source_dir) {
        std::fprintf(stderr, "headon bench --reenact: --rig RIGDIR and --source SEQDIR are required\n");
        return 2;
    }
    if (!gpu) return 1;
    if (!options.frame_limit) options.frame_limit = 60;
    auto session = ReenactSession::open(*gpu, options, "bench --reenact");
    if (!session) {
        std::fprintf(stderr, "headon bench --reenact: %s\n", session.error().reason.c_str());
        return 1;
    }
    if (session->frame_count <= k_skipped) {
        std::fprintf(stderr, "headon bench --reenact: --frames must exceed the %zu skipped frames\n", k_skipped);
        return 2;
    }
    std::map<std::string, Column> columns;
    std::vector<std::string> order{"face_tracking", "body_tracking", "transfer", "synthesis", "compositing", "total"};
    columns["face_tracking"] = {"face tracking (landmarks, face solve, gaze)", 10.9, {}};
    columns["body_tracking"] = {"body tracking (torso ICP)", 1.3, {}};
    columns["transfer"] = {"transfer (IK, face correction)", 1.1, {}};
    columns["synthesis"] = {"synthesis (deformation, video-based rendering)", 4.4, {}};
    columns["compositing"] = {"compositing (mouth warp, Poisson)", 3.3, {}};
    columns["total"] = {"total", 21.0, {}};
    std::vector<double> latency;
    std::map<std::string, std::vector<double>> pass_ms;
    std::deque<Clock::time_point> read_at;  // with smoothing an output is one frame late
    std::map<std::string, std::vector<double>> tracking_pass_ms;
    Progress progress("headon bench --reenact: frame", session->frame_count);
    for (size_t f = 0; f < session->frame_count; ++f) {
        read_at.push_back(Clock::now());
        const auto landmarks_start = Clock::now();
        auto input = session->read(f);
        if (!input) {
            std::fprintf(stderr, "headon bench --reenact: %s\n", input.error().reason.c_str());
            return 1;
        }
        const double read_and_landmarks_ms = ms_since(landmarks_start);
        auto done = session->reenactor->next(f, input->colour, input->depth_mm, input->landmarks);
        if (!done) {
            std::fprintf(stderr, "headon bench --reenact: %s\n", done.error().reason.c_str());
            return 1;
        }
        if (!*done) continue;
        const reenact::ReenactedFrame& r = **done;
        const double output_latency = ms_since(read_at.front());
        read_at.pop_front();
        progress.update(f + 1);
        if (r.source_frame < k_skipped) continue;
        const reenact::StageTimes& t = r.times;
        const double compositing = t.compositing_gpu_ms;
        columns["face_tracking"].ms.push_back(read_and_landmarks_ms + t.face_ms + t.gaze_ms);
        columns["body_tracking"].ms.push_back(t.body_ms);
        columns["transfer"].ms.push_back(t.transfer_ms);
        columns["synthesis"].ms.push_back(t.synthesis_ms - compositing);
        columns["compositing"].ms.push_back(compositing);
        columns["total"].ms.push_back(read_and_landmarks_ms + t.total_ms());
        latency.push_back(output_latency);
        for (const auto& p : r.synthesis_profile.passes) pass_ms[p.name].push_back(p.ms);
        for (const auto& [name, ms] : r.tracking_pass_ms) tracking_pass_ms[name].push_back(ms);
    }
    progress.end_line();
    if (gpu->validation_message_count()) {
        std::fprintf(stderr, "headon bench --reenact: %u validation message(s)\n", gpu->validation_message_count());
        return 1;
    }
    const io::RigBundle& rig = *session->rig;
    std::printf("reenactment, %d x %d source -> %d x %d target, %zu frames timed (median ms; the paper: GTX 1080 Ti, 640 x 480)\n",
                session->source_camera.width, session->source_camera.height, rig.colour.width, rig.colour.height,
                columns["total"].ms.size());
    nlohmann::json report = {{"device", gpu->info().name},
                             {"source", {session->source_camera.width, session->source_camera.height}},
                             {"target", {rig.colour.width, rig.colour.height}},
                             {"frames_timed", columns["total"].ms.size()}};
    for (const std::string& key : order) {
        const Column& c = columns[key];
        const double m = median(c.ms);
        std::printf("  %-50s %9.1f ms   (paper %.1f)\n", c.name, m, c.paper_ms);
        report[key + "_ms"] = m;
    }
    const double total = median(columns["total"].ms);
    report["fps"] = total > 0 ? 1000.0 / total : 0.0;
    report["latency_ms"] = median(latency);
    report["paper_fps"] = 47.5;
    std::printf("  %-50s %9.2f      (paper 47.5)\n", "frames per second", report["fps"].get<double>());
    std::printf("  %-50s %9.1f ms\n", "capture-to-output latency", report["latency_ms"].get<double>());
    nlohmann::json passes = nlohmann::json::object();
    std::printf("renderer graph, GPU per pass (median ms; those of 0.05 ms and more):\n");
    for (const auto& [name, values] : pass_ms) {
        passes[name] = median(values);
        if (passes[name].get<double>() >= 0.05) std::printf("  %-50s %9.2f\n", name.c_str(), passes[name].get<double>());
    }
    report["synthesis_passes_gpu_ms"] = passes;
    nlohmann::json face_passes = nlohmann::json::object();
    std::printf("face tracker, GPU per kind of pass (median ms):\n");
    for (const auto& [name, values] : tracking_pass_ms) {
        face_passes[name] = median(values);
        std::printf("  %-50s %9.2f\n", name.c_str(), face_passes[name].get<double>());
    }
    report["face_tracking_passes_gpu_ms"] = face_passes;
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon bench --reenact: --json: %s\n", ok.error().reason.c_str());
            return 1;
        }
    return 0;
}

}  // namespace headon::cli
