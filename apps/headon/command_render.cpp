// `headon render --rig RIGDIR (--params FILE.jsonl | --groundtruth SEQDIR) --out OUT.mp4|DIR [--baseline mesh]`
// `headon eval render --rig RIGDIR --groundtruth SEQDIR [--json FILE] [--side-by-side OUT.png]`
// The target re-rendered from its rig by video-based rendering (issue 10, compute/vbr), and
// self-reenactment measured against a synthetic actor's own frames.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/picture_file.h"
#include "apps/headon/progress.h"
#include "compute/vbr/render_metrics.h"
#include "compute/vbr/render_session.h"
#include "engine/io/atomic_file.h"
#include "engine/io/frame_sink.h"
#include "engine/io/image_io.h"
#include "engine/io/image_mat.h"
#include "engine/io/image_write.h"
#include "engine/io/sequence.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace fs = std::filesystem;

namespace {

void print_render_help() {
    std::puts(
        "usage: headon render --rig RIGDIR (--params FILE.jsonl | --groundtruth SEQDIR) --out OUT.mp4|DIR [options]\n"
        "  --rig RIGDIR          the target's rig (`headon calibrate`)\n"
        "  --params FILE.jsonl   one JSON object per frame: expression, torso/neck/head rotations, gaze\n"
        "                        (docs/formats.md \"Render parameters\")\n"
        "  --groundtruth SEQDIR  or the parameters of a synthetic sequence of the same actor (its ground truth)\n"
        "  --out OUT.mp4|DIR     an mp4 video, or a folder of PNG frames NNNNNN.png (written whole or not at all)\n"
        "  --fps F               the video's frame rate (default 30)\n"
        "  --baseline mesh       draw the deformed proxy with its fused vertex colours instead (paper Fig. 10)");
}

void print_eval_help() {
    std::puts(
        "usage: headon eval render --rig RIGDIR --groundtruth SEQDIR [--json FILE] [--side-by-side OUT.png]\n"
        "  self-reenactment: the rig rendered with a synthetic sequence's true parameters against that sequence's\n"
        "  frames, over the portrait region (the true foreground dilated by 10 px): mean l2 RGB distance, PSNR,\n"
        "  SSIM, for video-based rendering and for the mesh baseline\n"
        "  --json FILE           l2_mean, psnr_db, ssim, baseline_l2_mean, baseline_psnr_db, baseline_ssim, l2_below_baseline,\n"
        "                        ms_per_frame, per frame\n"
        "  --side-by-side PNG    ground truth | ours | baseline | error heat map, the worst and the median frame\n"
        "usage: headon eval gaze --sequence SEQDIR [--landmarks truth|dlib] [--head truth|none] [--rig RIGDIR] [--json FILE]\n"
        "  gaze and blinks against a synthetic sequence's truth (headon eval gaze --help)\n"
        "usage: headon eval reenact --rig RIGDIR --source SEQDIR [--groundtruth SEQDIR] [--json FILE]\n"
        "  the reenactment: self (l2 against --groundtruth's frames) and cross (the output re-tracked) (--help)");
}

int fail(const char* command, const std::string& reason) {
    std::fprintf(stderr, "headon %s: %s\n", command, reason.c_str());
    return 1;
}

Result<io::Sequence> open_matching_sequence(const fs::path& dir, const io::RigBundle& rig) {
    auto sequence = io::open_sequence(dir);
    if (!sequence) return sequence.error();
    if (!sequence->info.color || sequence->info.color->width != rig.colour.width || sequence->info.color->height != rig.colour.height)
        return make_error(quoted(dir) + ": its colour stream is not the size of the rig's colour camera");
    return sequence;
}

}  // namespace

int run_render(Args& args) {
    if (args.flag("--help")) {
        print_render_help();
        return 0;
    }
    auto rig_dir = args.value("--rig");
    auto params_path = args.value("--params");
    auto groundtruth = args.value("--groundtruth");
    auto out = args.value("--out");
    auto baseline = args.value("--baseline");
    const double fps = args.number("--fps", 30.0, NumberRange::above(0.0, 240.0, "frames per second"));
    auto gpu = open_gpu(args, "render");
    if (!args.finish("render")) return 2;
    if (!rig_dir || !out || params_path.has_value() == groundtruth.has_value()) {
        std::fprintf(stderr, "headon render: --rig RIGDIR, --out OUT and one of --params FILE or --groundtruth SEQDIR are required\n");
        print_render_help();
        return 2;
    }
    if (baseline && *baseline != "mesh") {
        std::fprintf(stderr, "headon render: --baseline takes \"mesh\", not %s\n", headon::quoted(fs::path(*baseline)).c_str());
        return 2;
    }
    if (!gpu) return 1;
    auto rig = io::open_rig_bundle(*rig_dir);
    if (!rig) return fail("render", rig.error().reason);
    Result<std::vector<vbr::FrameParams>> params = make_error("");
    if (params_path) {
        params = vbr::read_render_params(*params_path, rig->mesh.morphs.target_count(), vbr::rig_gaze_class_count(*rig));
    } else {
        auto sequence = open_matching_sequence(*groundtruth, *rig);
        if (!sequence) return fail("render", sequence.error().reason);
        params = vbr::rig_params_from_groundtruth(*rig, *sequence);
    }
    if (!params) return fail("render", params.error().reason);
    auto renderer = vbr::Renderer::create(*gpu, *rig);
    if (!renderer) return fail("render", renderer.error().reason);
    auto sink = io::FrameSink::create(*out, fps, rig->colour.width, rig->colour.height);
    if (!sink) return fail("render", sink.error().reason);

    graph::TransientPool pool(*gpu);
    const vbr::RenderMode mode = baseline ? vbr::RenderMode::mesh : vbr::RenderMode::video;
    Progress progress("headon render", params->size());
    double gpu_ms = 0;
    for (size_t i = 0; i < params->size(); ++i) {
        auto frame = (*renderer)->render(pool, (*params)[i].pose, mode);
        if (!frame) return fail("render", "frame " + std::to_string((*params)[i].frame) + ": " + frame.error().reason);
        if (auto ok = sink->write(frame->colour); !ok) return fail("render", ok.error().reason);
        gpu_ms += frame->profile.total_ms();
        progress.update(i + 1, "%.1f ms GPU", frame->profile.total_ms());
    }
    progress.end_line();
    if (gpu->validation_message_count()) return fail("render", std::to_string(gpu->validation_message_count()) + " validation message(s)");
    if (auto ok = sink->finish(); !ok) return fail("render", ok.error().reason);
    std::printf("rendered %zu frames (%s) into %s: %.1f ms GPU per frame\n", params->size(), baseline ? "mesh baseline" : "video-based",
                out->c_str(), gpu_ms / double(std::max<size_t>(1, params->size())));
    return 0;
}

int run_eval(Args& args) {
    const std::optional<std::string> what = args.positional();
    if (what && *what == "gaze") return run_eval_gaze(args);  // command_eval_gaze.cpp
    if (what && *what == "torso") return run_eval_torso(args);
    if (what && *what == "reenact") return run_eval_reenact(args);  // command_eval_reenact.cpp
    if (args.flag("--help") || !what) {
        print_eval_help();
        return what ? 0 : 2;
    }
    if (*what != "render") {
        std::fprintf(stderr, "headon eval: unknown evaluation %s (known: render, gaze, torso, reenact)\n", headon::quoted(fs::path(*what)).c_str());
        return 2;
    }
    auto rig_dir = args.value("--rig");
    auto groundtruth = args.value("--groundtruth");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--side-by-side");
    auto gpu = open_gpu(args, "eval render");
    if (!args.finish("eval render")) return 2;
    if (!rig_dir || !groundtruth) {
        std::fprintf(stderr, "headon eval render: --rig RIGDIR and --groundtruth SEQDIR are required\n");
        print_eval_help();
        return 2;
    }
    if (!gpu) return 1;
    const char* command = "eval render";
    auto rig = io::open_rig_bundle(*rig_dir);
    if (!rig) return fail(command, rig.error().reason);
    auto sequence = open_matching_sequence(*groundtruth, *rig);
    if (!sequence) return fail(command, sequence.error().reason);
    std::vector<double> head_residual_m;
    auto params = vbr::rig_params_from_groundtruth(*rig, *sequence, &head_residual_m);
    if (!params) return fail(command, params.error().reason);
    auto renderer = vbr::Renderer::create(*gpu, *rig);
    if (!renderer) return fail(command, renderer.error().reason);

    struct FrameResult {
        vbr::ImageErrors ours, baseline;
        double ms = 0;
        std::vector<uchar> truth_png, ours_png, baseline_png, heat_png;  // for the side-by-side picture
    };
    std::vector<FrameResult> results;
    graph::TransientPool pool(*gpu);
    Progress progress("headon eval render", params->size());
    for (size_t i = 0; i < params->size(); ++i) {
        const size_t f = (*params)[i].frame;
        const io::FrameGroundTruth& truth = io::frame_groundtruth(*sequence, f);
        const std::string mask_file = truth.extra.value("masks", nlohmann::json::object()).value("foreground", "");
        if (mask_file.empty()) return fail(command, quoted(sequence->dir) + ": frame " + std::to_string(f) + " has no foreground mask");
        auto mask = io::read_grey_png(sequence->dir / mask_file);
        if (!mask) return fail(command, mask.error().reason);
        auto colour = io::read_color(sequence->dir / sequence->frames[f].color_file);
        if (!colour) return fail(command, colour.error().reason);
        const auto start = std::chrono::steady_clock::now();
        auto ours = (*renderer)->render(pool, (*params)[i].pose, vbr::RenderMode::video);
        if (!ours) return fail(command, "frame " + std::to_string(f) + ": " + ours.error().reason);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        auto mesh = (*renderer)->render(pool, (*params)[i].pose, vbr::RenderMode::mesh);
        if (!mesh) return fail(command, "frame " + std::to_string(f) + ": " + mesh.error().reason);
        const cv::Mat truth_mat = io::mat_view(*colour), ours_mat = io::mat_view(ours->colour), mesh_mat = io::mat_view(mesh->colour);
        const cv::Mat region = vbr::portrait_region(io::mat_view(*mask));
        FrameResult r{vbr::compare_images(truth_mat, ours_mat, region), vbr::compare_images(truth_mat, mesh_mat, region), ms};
        if (picture_path) {
            auto encode = [](const cv::Mat& rgb, std::vector<uchar>& png) {
                cv::Mat bgr;
                cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
                cv::imencode(".png", bgr, png);
            };
            encode(truth_mat, r.truth_png), encode(ours_mat, r.ours_png), encode(mesh_mat, r.baseline_png);
            encode(vbr::error_heat_map(truth_mat, ours_mat, region), r.heat_png);
        }
        results.push_back(std::move(r));
        progress.update(i + 1, "l2 %.4f (baseline %.4f)", results.back().ours.l2_mean, results.back().baseline.l2_mean);
    }
    progress.end_line();
    if (gpu->validation_message_count()) return fail(command, std::to_string(gpu->validation_message_count()) + " validation message(s)");

    auto mean_of = [&](auto field) {
        double sum = 0;
        for (const FrameResult& r : results) sum += field(r);
        return sum / double(std::max<size_t>(1, results.size()));
    };
    nlohmann::json json = {
        {"frames", results.size()},
        {"l2_mean", mean_of([](const FrameResult& r) { return r.ours.l2_mean; })},
        {"psnr_db", mean_of([](const FrameResult& r) { return r.ours.psnr_db; })},
        {"ssim", mean_of([](const FrameResult& r) { return r.ours.ssim; })},
        {"baseline_l2_mean", mean_of([](const FrameResult& r) { return r.baseline.l2_mean; })},
        {"baseline_psnr_db", mean_of([](const FrameResult& r) { return r.baseline.psnr_db; })},
        {"baseline_ssim", mean_of([](const FrameResult& r) { return r.baseline.ssim; })},
        {"ms_per_frame", mean_of([](const FrameResult& r) { return r.ms; })},
        {"head_residual_mm_max", 1000.0 * (head_residual_m.empty() ? 0.0 : *std::max_element(head_residual_m.begin(), head_residual_m.end()))},
        {"region", "the true foreground dilated by 10 px"},
        {"l2_definition", "mean per-pixel Euclidean RGB distance, colours in [0, 1] (not divided by sqrt 3)"}};
    json["l2_below_baseline"] = json["baseline_l2_mean"].get<double>() - json["l2_mean"].get<double>();
    nlohmann::json per_frame = nlohmann::json::array();
    for (size_t i = 0; i < results.size(); ++i)
        per_frame.push_back({{"frame", (*params)[i].frame}, {"l2", results[i].ours.l2_mean}, {"baseline_l2", results[i].baseline.l2_mean},
                             {"psnr_db", results[i].ours.psnr_db}, {"ssim", results[i].ours.ssim}});
    json["per_frame"] = per_frame;
    std::printf("self-reenactment over %zu frames of %s:\n", results.size(), groundtruth->c_str());
    std::printf("  video-based  l2 %.4f  PSNR %.2f dB  SSIM %.4f\n", json["l2_mean"].get<double>(), json["psnr_db"].get<double>(),
                json["ssim"].get<double>());
    std::printf("  mesh         l2 %.4f  PSNR %.2f dB  SSIM %.4f\n", json["baseline_l2_mean"].get<double>(),
                json["baseline_psnr_db"].get<double>(), json["baseline_ssim"].get<double>());
    std::printf("  %.1f ms per frame (wall, video-based)\n", json["ms_per_frame"].get<double>());

    if (picture_path && !results.empty()) {
        std::vector<size_t> order(results.size());
        std::iota(order.begin(), order.end(), size_t(0));
        std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return results[a].ours.l2_mean < results[b].ours.l2_mean; });
        std::vector<cv::Mat> rows;
        for (size_t index : {order.back(), order[order.size() / 2]}) {
            const FrameResult& r = results[index];
            std::vector<cv::Mat> tiles;
            for (const auto* png : {&r.truth_png, &r.ours_png, &r.baseline_png, &r.heat_png}) tiles.push_back(cv::imdecode(*png, cv::IMREAD_COLOR));
            cv::Mat row;
            cv::hconcat(tiles, row);
            cv::putText(row, "frame " + std::to_string((*params)[index].frame) + (index == order.back() ? " (worst)" : " (median)"),
                        {8, 24}, cv::FONT_HERSHEY_SIMPLEX, 0.7, {255, 255, 255}, 2);
            rows.push_back(row);
        }
        cv::Mat picture;
        cv::vconcat(rows, picture);
        if (auto ok = write_picture_png(*picture_path, picture); !ok) return fail(command, "--side-by-side: " + ok.error().reason);
    }
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail(command, "--json: " + ok.error().reason);
    return 0;
}

}  // namespace headon::cli
