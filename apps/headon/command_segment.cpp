// `headon segment --sequence BODY --proxy MESH.ply --background DIR --out MASKDIR [--groundtruth]
//                 [--json FILE] [--first N --last M] [--picture FILE.png] [--per-frame] [--overwrite]`
// Space-time foreground segmentation of a calibration sequence (compute/segmentation, paper §5.1):
// one 8-bit alpha PNG per frame in MASKDIR, written atomically. With --groundtruth (synthetic
// input) the masks are scored against the studio's true masks, beside per-frame GrabCut.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/segmentation/segmentation_io.h"
#include "compute/segmentation/segmentation_metrics.h"
#include "compute/segmentation/space_time_grabcut.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

namespace {

constexpr int k_max_frame_id = 10'000'000;

void print_segment_help() {
    std::puts(
        "usage: headon segment --sequence DIR --proxy MESH.ply --background DIR --out MASKDIR [options]\n"
        "  --sequence DIR        a body-calibration sequence folder (colour with intrinsics; depth used when registered)\n"
        "  --proxy MESH.ply      the proxy of `headon reconstruct` on these frames, with MESH.poses.txt beside it\n"
        "  --background DIR      a recording of the empty scene (the per-pixel median of its frames is used)\n"
        "  --out MASKDIR         the masks: NNNNNN.png (8-bit alpha) per frame and segmentation.json, written atomically\n"
        "  --overwrite           replace an earlier mask folder\n"
        "  --first N --last M    frame indices to segment, 0 .. 10000000 (default: all)\n"
        "  --per-frame           GrabCut on each frame alone (no x- and y-slices): the comparison\n"
        "  --groundtruth         score against the sequence's true masks (synthetic studio): IoU and flicker,\n"
        "                        and the same for per-frame GrabCut\n"
        "  --json FILE           write frames, seconds per stage, the scores\n"
        "  --picture FILE.png    a few frames side by side with the mask's outline (green) and the proxy's (red)\n"
        "  --device D --validation");
}

std::vector<cv::Mat> masks_of(const std::vector<cv::Mat>& alpha) {
    std::vector<cv::Mat> masks;
    for (const cv::Mat& a : alpha) masks.push_back(segmentation::alpha_mask(a));
    return masks;
}

}  // namespace

int run_segment(Args& args) {
    if (args.flag("--help")) {
        print_segment_help();
        return 0;
    }
    segmentation::SegmentationSources sources;
    auto sequence_dir = args.value("--sequence");
    auto proxy_path = args.value("--proxy");
    auto background_dir = args.value("--background");
    auto out_dir = args.value("--out");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--picture");
    sources.first = args.integer("--first", -1, 0, k_max_frame_id);
    sources.last = args.integer("--last", -1, 0, k_max_frame_id);
    sources.with_groundtruth = args.flag("--groundtruth");
    const bool overwrite = args.flag("--overwrite");
    segmentation::SegmentationParams params;
    params.space_time = !args.flag("--per-frame");
    auto gpu = open_gpu(args, "segment");
    if (!args.finish("segment")) return 2;
    if (!sequence_dir || !proxy_path || !background_dir || !out_dir) {
        std::fprintf(stderr, "headon segment: --sequence DIR, --proxy MESH.ply, --background DIR and --out MASKDIR are required\n");
        print_segment_help();
        return 2;
    }
    if (sources.first >= 0 && sources.last >= 0 && sources.last < sources.first) {
        std::fprintf(stderr, "headon segment: --last %d is before --first %d\n", sources.last, sources.first);
        return 2;
    }
    const std::filesystem::path out = *out_dir;
    if (const auto parent = out.lexically_normal().parent_path(); !parent.empty() && !std::filesystem::is_directory(parent)) {
        std::fprintf(stderr, "headon segment: --out: the folder '%s' does not exist\n", parent.c_str());
        return 2;
    }
    if (!gpu) return 1;
    sources.sequence = *sequence_dir;
    sources.proxy = *proxy_path;
    sources.background = *background_dir;

    std::fprintf(stderr, "headon segment: loading %s\n", sequence_dir->c_str());
    auto loaded = segmentation::load_segmentation_input(sources);
    if (!loaded) {
        std::fprintf(stderr, "headon segment: %s\n", loaded.error().reason.c_str());
        return 1;
    }
    if (!loaded->depth_used) std::fprintf(stderr, "headon segment: colour only: %s\n", loaded->depth_note.c_str());

    graph::TransientPool pool(*gpu);
    std::unique_ptr<Progress> progress;
    std::string current;
    auto on_progress = [&](const char* stage, size_t done, size_t total) {
        if (current != stage) {
            if (progress) progress->end_line();
            current = stage;
            progress = std::make_unique<Progress>("headon segment: " + current, total);
        }
        progress->update(done);
    };
    auto result = segmentation::segment_sequence(*gpu, pool, loaded->input, params, on_progress);
    if (progress) progress->end_line();
    progress.reset();
    if (!result) {
        std::fprintf(stderr, "headon segment: %s\n", result.error().reason.c_str());
        return 1;
    }
    if (gpu->validation_message_count()) {
        std::fprintf(stderr, "headon segment: %u validation message(s)\n", gpu->validation_message_count());
        return 1;
    }
    const auto& s = result->seconds;
    nlohmann::json seconds = {{"proxy", s.proxy},         {"trimap", s.trimap},       {"grabcut_t", s.grabcut_t},
                              {"grabcut_x", s.grabcut_x}, {"grabcut_y", s.grabcut_y}, {"consolidate", s.consolidate},
                              {"total", s.total()}};
    const cv::Rect roi = result->roi;
    nlohmann::json summary = {{"sequence", *sequence_dir},
                              {"proxy", *proxy_path},
                              {"background", *background_dir},
                              {"method", params.space_time ? "space-time GrabCut (t, x, y slices, union)" : "per-frame GrabCut"},
                              {"alpha", params.space_time ? "0 where no slice labels the pixel foreground, else 128 / 192 / 255 for 1 / 2 / 3 of the t-, x- and y-slices; mask = alpha >= 128"
                                                          : "255 where GrabCut labels the pixel foreground"},
                              {"depth_used", loaded->depth_used},
                              {"roi", {roi.x, roi.y, roi.width, roi.height}},
                              {"slices_cut", {result->slices_cut[0], result->slices_cut[1], result->slices_cut[2]}},
                              {"seconds", seconds}};
    if (auto ok = segmentation::write_mask_folder(out, result->alpha, loaded->frame_indices, summary, overwrite); !ok) {
        std::fprintf(stderr, "headon segment: --out: %s\n", ok.error().reason.c_str());
        return 1;
    }
    if (picture_path)
        if (auto ok = segmentation::write_segmentation_picture(*picture_path, loaded->input.colour, result->alpha, result->initial);
            !ok) {
            std::fprintf(stderr, "headon segment: --picture: %s\n", ok.error().reason.c_str());
            return 1;
        }

    const size_t frames = loaded->frame_indices.size();
    std::printf("sequence      %s (%zu frames%s)\n", sequence_dir->c_str(), frames, loaded->depth_used ? ", colour + depth" : ", colour");
    std::printf("masks         %s (%s)\n", out.c_str(), summary["method"].get<std::string>().c_str());
    std::printf("roi           %dx%d at (%d, %d); GrabCut ran on %d t-, %d x-, %d y-slices\n", roi.width, roi.height, roi.x,
                roi.y, result->slices_cut[0], result->slices_cut[1], result->slices_cut[2]);
    std::printf("seconds       proxy %.2f, trimap %.2f, grabcut t %.2f x %.2f y %.2f, consolidate %.2f, total %.2f\n", s.proxy,
                s.trimap, s.grabcut_t, s.grabcut_x, s.grabcut_y, s.consolidate, s.total());
    nlohmann::json scores;
    if (sources.with_groundtruth) {
        const std::vector<cv::Mat> masks = masks_of(result->alpha);
        scores = {{"segmentation_iou", segmentation::mean_iou(masks, loaded->truth)},
                  {"segmentation_iou_per_frame_grabcut", segmentation::mean_iou(result->per_frame, loaded->truth)},
                  {"segmentation_iou_proxy", segmentation::mean_iou(result->initial, loaded->truth)},
                  {"flicker", segmentation::flicker(masks, loaded->truth)},
                  {"flicker_per_frame_grabcut", segmentation::flicker(result->per_frame, loaded->truth)},
                  {"segmentation_iou_trimap", segmentation::mean_iou(result->trimap, loaded->truth)},
                  {"flicker_trimap", segmentation::flicker(result->trimap, loaded->truth)}};
        if (params.space_time) {
            scores["segmentation_iou_x_slices"] = segmentation::mean_iou(result->x_slices, loaded->truth);
            scores["segmentation_iou_y_slices"] = segmentation::mean_iou(result->y_slices, loaded->truth);
            scores["flicker_x_slices"] = segmentation::flicker(result->x_slices, loaded->truth);
            scores["flicker_y_slices"] = segmentation::flicker(result->y_slices, loaded->truth);
        }
        double worst = 1;
        for (size_t i = 0; i < frames; ++i) worst = std::min(worst, segmentation::mask_iou(masks[i], loaded->truth[i]));
        scores["segmentation_iou_min"] = worst;
        std::printf("iou           %.4f (worst frame %.4f); per-frame GrabCut %.4f; the proxy alone %.4f\n",
                    scores["segmentation_iou"].get<double>(), worst,
                    scores["segmentation_iou_per_frame_grabcut"].get<double>(), scores["segmentation_iou_proxy"].get<double>());
        std::printf("flicker       %.5f; per-frame GrabCut %.5f\n", scores["flicker"].get<double>(),
                    scores["flicker_per_frame_grabcut"].get<double>());
    }
    if (json_path) {
        nlohmann::json j = summary;
        j["frames"] = frames;
        if (!scores.is_null()) j.update(scores);
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon segment: --json: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
