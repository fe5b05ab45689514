// `headon convert --from tum|7scenes|biwi|redwood|video|images SRC --out DIR [options]`
// Imports a dataset into a sequence folder (docs/formats.md) and, with --verify, reads it back and
// compares every frame with the source.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"
#include "engine/io/atomic_file.h"
#include "engine/io/import/convert.h"
#include "engine/io/import/importer.h"

namespace headon::cli {

namespace {

void print_convert_help() {
    std::puts(
        "usage: headon convert --from KIND SRC --out DIR [options]\n"
        "  KIND: tum (rgb.txt, depth.txt, groundtruth.txt), 7scenes, biwi, redwood (Open3D test data),\n"
        "        video (mp4, mkv, avi, ...: colour only), images (a folder of colour images)\n"
        "  --out DIR                 the sequence folder to write (appears only when complete)\n"
        "  --overwrite               replace DIR if it is a sequence folder\n"
        "  --max-frames N            convert the first N frames only (1 .. 100000000)\n"
        "  --verify                  read DIR back and compare every frame with the source, bit for bit\n"
        "  --json FILE               write frames, camera_poses, head_poses, verified_frames, mismatches\n"
        "  --skip-missing            tum: import the associated frames whose images exist\n"
        "  --max-difference S        tum: rgb/depth association window in seconds, above 0, at most 10\n"
        "                            (default 0.02)\n"
        "  --groundtruth-tolerance S tum: pose interpolation window in seconds, above 0, at most 10\n"
        "                            (default 0.02)\n"
        "  --frame-offset N          biwi: original number of the first frame, 0 .. 1000000 (default 3)\n"
        "  --fps F                   images: frame rate, above 0, at most 1000 (default 30); video: used if\n"
        "                            the file has none\n"
        "  --color-intrinsics fx,fy,cx,cy   colour pinhole with integer pixel centres (OpenCV's convention);\n"
        "                            fx, fy above 0");
}

// fx,fy,cx,cy: focal lengths above 0, principal point within a generous margin of any image.
bool parse_four(const std::string& text, std::array<double, 4>& out) {
    std::stringstream in(text);
    std::string part;
    size_t n = 0;
    while (std::getline(in, part, ',')) {
        const NumberRange range = n < 2 ? NumberRange::above(0, 1e5) : NumberRange::closed(-1e5, 1e5);
        if (n >= 4 || parse_number(part, range, out[n]) != NumberCheck::ok) return false;
        ++n;
    }
    return n == 4;
}

// The importers' (done, total) callback, total 0 while it is not known, on the shared progress line.
io::ProgressCallback frame_progress(Progress& progress) {
    return [&progress](size_t done, size_t total) {
        progress.set_total(total);
        progress.update(done, "frames");
    };
}

}  // namespace

int run_convert(Args& args) {
    if (args.flag("--help")) {
        print_convert_help();
        return 0;
    }
    auto kind = args.value("--from");
    auto out = args.value("--out");
    auto json_path = args.value("--json");
    const bool overwrite = args.flag("--overwrite");
    const bool verify = args.flag("--verify");
    io::ImportOptions options;
    options.skip_missing = args.flag("--skip-missing");
    if (auto n = args.integer("--max-frames", 1, 100'000'000)) options.max_frames = size_t(*n);
    if (auto n = args.integer("--frame-offset", 0, 1'000'000)) options.frame_offset = int(*n);
    options.max_difference_s = args.number("--max-difference", options.max_difference_s, NumberRange::above(0, 10, "s"));
    options.groundtruth_tolerance_s =
        args.number("--groundtruth-tolerance", options.groundtruth_tolerance_s, NumberRange::above(0, 10, "s"));
    options.fps = args.number("--fps", options.fps, NumberRange::above(0, 1000, "frames/s"));
    bool bad = false;
    if (auto text = args.value("--color-intrinsics")) {
        std::array<double, 4> k{};
        if (!parse_four(*text, k)) {
            std::fprintf(stderr, "headon convert: --color-intrinsics expects fx,fy,cx,cy (fx, fy in (0, 100000], "
                         "cx, cy in [-100000, 100000]), got '%s'\n", text->c_str());
            bad = true;
        }
        options.color_intrinsics = k;
    }
    auto source = args.positional();
    if (!args.finish("convert") || bad) return 2;
    if (!kind || !source || !out) {
        std::fprintf(stderr, "headon convert: --from KIND SRC and --out DIR are required\n");
        print_convert_help();
        return 2;
    }
    const auto& kinds = io::importer_kinds();
    if (std::find(kinds.begin(), kinds.end(), *kind) == kinds.end()) {
        std::fprintf(stderr, "headon convert: unknown --from '%s' (tum, 7scenes, biwi, redwood, video, images)\n",
                     kind->c_str());
        return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    auto importer = io::open_importer(*kind, *source, options);
    if (!importer) {
        std::fprintf(stderr, "headon convert: %s\n", importer.error().reason.c_str());
        return 1;
    }
    Progress written("headon convert: wrote", 0);
    auto frames = io::convert_to_sequence(**importer, *out, {.overwrite = overwrite, .progress = frame_progress(written)});
    written.end_line();
    if (!frames) {
        std::fprintf(stderr, "headon convert: %s\n", frames.error().reason.c_str());
        return 1;
    }

    auto sequence = io::open_sequence(*out);
    if (!sequence) {
        std::fprintf(stderr, "headon convert: %s\n", sequence.error().reason.c_str());
        return 1;
    }
    size_t camera_poses = 0, head_poses = 0;
    for (const auto& gt : sequence->groundtruth) {
        camera_poses += bool(gt.camera_to_world);
        head_poses += bool(gt.head_pose);
    }
    const io::SequenceInfo& info = sequence->info;
    std::printf("source        %s %s\n", kind->c_str(), source->c_str());
    std::printf("sequence      %s\n", out->c_str());
    std::printf("sensor        %s\n", info.sensor.c_str());
    std::printf("frames        %zu\n", *frames);
    if (info.color)
        std::printf("colour        %dx%d, intrinsics %s\n", info.color->width, info.color->height,
                    info.color->calibration ? "known" : "unknown");
    if (info.depth)
        std::printf("depth         %dx%d, %s, unit %g m, intrinsics %s\n", info.depth->width, info.depth->height,
                    info.depth->encoding == io::DepthEncoding::png_u16 ? "uint16 PNG" : "float32 EXR",
                    info.depth->unit_m, info.depth->calibration ? "known" : "unknown");
    std::printf("ground truth  %zu camera poses, %zu head poses\n", camera_poses, head_poses);
    for (const std::string& note : (*importer)->notes()) std::printf("note          %s\n", note.c_str());

    std::optional<io::VerifyReport> report;
    if (verify) {
        auto fresh = io::open_importer(*kind, *source, options);
        if (!fresh) {
            std::fprintf(stderr, "headon convert: verify: %s\n", fresh.error().reason.c_str());
            return 1;
        }
        Progress checked("headon convert: verified", 0);
        auto result = io::verify_against_source(**fresh, *sequence, frame_progress(checked));
        checked.end_line();
        if (!result) {
            std::fprintf(stderr, "headon convert: verify: %s\n", result.error().reason.c_str());
            return 1;
        }
        report = *result;
        std::printf("verify        %zu frames: %zu timestamp, %zu colour, %zu depth, %zu ground-truth mismatches%s%s\n",
                    report->frames, report->timestamp_mismatches, report->color_mismatches, report->depth_mismatches,
                    report->groundtruth_mismatches, report->ok() ? " (bit-exact)" : "; first: ",
                    report->first_mismatch.c_str());
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("time          %.2f s\n", seconds);

    if (json_path) {
        nlohmann::json j = {{"from", *kind},
                            {"source", *source},
                            {"out", *out},
                            {"frames", *frames},
                            {"color", bool(info.color)},
                            {"depth", bool(info.depth)},
                            {"camera_poses", camera_poses},
                            {"head_poses", head_poses},
                            {"seconds", seconds}};
        if (report) {
            j["verified_frames"] = report->frames;
            j["mismatches"] = report->timestamp_mismatches + report->color_mismatches +
                                     report->depth_mismatches + report->groundtruth_mismatches;
        }
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon convert: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return report && !report->ok() ? 1 : 0;
}

}  // namespace headon::cli
