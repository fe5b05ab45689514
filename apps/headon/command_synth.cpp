// `headon synth --actor SEED --scenario NAME --out DIR [--frames N] [--fps F] [--sensor xtion|kinect]
//  [--meshes all] [--overwrite] [--contact-sheet FILE.png] [--face-model FILE.glb | --ict TARBALL]
//  [--json FILE]`: renders a synthetic actor into a sequence folder with ground truth
// (compute/synth/studio.h, docs/synthetic.md). Progress on stderr (apps/headon/progress.h).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/progress.h"
#include "compute/synth/studio.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

namespace {

void print_help() {
    std::puts(
        "usage: headon synth --actor SEED --scenario NAME --out DIR [options]\n"
        "\n"
        "  --actor SEED          the actor: any integer 0 .. 18446744073709551615 (identity, looks, lighting)\n"
        "  --scenario NAME       body-calibration (10 s swivel -90..+90 deg), eye-calibration (20 s gaze grid,\n"
        "                        blinks), performance (talking, head motion), background (the empty scene)\n"
        "  --out DIR             the sequence folder (written atomically; --overwrite replaces a sequence)\n"
        "  --frames N            number of frames, 1 .. 100000 (default: the scenario's duration at --fps)\n"
        "  --fps F               frame rate, above 0 and at most 240 (default 30)\n"
        "  --sensor xtion|kinect intrinsics and noise model (default xtion: 640x480, fx = fy = 570.3)\n"
        "  --meshes all          a ground-truth PLY for every frame (default: frame 0 only)\n"
        "  --contact-sheet FILE  also write a PNG contact sheet of the sequence\n"
        "  --face-model FILE     the converted face model (else --ict TARBALL is converted first, ~20 s)\n"
        "  --json FILE           timings and counts as JSON");
}

}  // namespace

int run_synth(Args& args) {
    if (args.flag("--help")) {
        print_help();
        return 0;
    }
    auto seed = args.unsigned_integer("--actor", 0, UINT64_MAX);
    auto scenario = args.value("--scenario");
    auto out = args.value("--out");
    auto frames = args.integer("--frames", 1, synth::k_max_frames);
    auto fps = args.number("--fps", NumberRange::above(0, synth::k_max_fps, "frames/s"));
    const std::string sensor_name = args.value("--sensor").value_or("xtion");
    auto meshes = args.value("--meshes");
    const bool overwrite = args.flag("--overwrite");
    auto contact_sheet = args.value("--contact-sheet");
    auto face_model_path = args.value("--face-model");
    std::filesystem::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto json_path = args.value("--json");
    auto fail = [](const std::string& message) {
        std::fprintf(stderr, "headon synth: %s\n", message.c_str());
        return 2;
    };
    if (args.failed()) return 2;  // a refused number, reported by Args
    if (!seed || !scenario || !out) {
        print_help();
        return fail("--actor, --scenario and --out are required");
    }
    synth::StudioOptions options;
    options.seed = *seed;
    auto parsed_scenario = synth::parse_scenario(*scenario);
    if (!parsed_scenario)
        return fail("unknown --scenario '" + *scenario + "' (body-calibration, eye-calibration, performance, background)");
    options.scenario = *parsed_scenario;
    options.out = *out;
    if (frames) options.frames = uint32_t(*frames);
    if (fps) options.fps = *fps;
    auto sensor = synth::sensor_preset(sensor_name);
    if (!sensor) return fail("unknown --sensor '" + sensor_name + "' (xtion, kinect)");
    options.sensor = *sensor;
    if (meshes && *meshes != "all") return fail("--meshes takes 'all' (frame 0's mesh is always written)");
    options.all_meshes = meshes.has_value();
    options.overwrite = overwrite;
    if (contact_sheet) options.contact_sheet = std::filesystem::path(*contact_sheet);
    auto gpu = open_gpu(args, "synth");
    if (!args.finish("synth")) return 2;
    if (!gpu) return 1;

    auto model = load_or_convert_face_model(face_model_path, ict, "synth");
    if (!model) {
        std::fprintf(stderr, "headon synth: the face model: %s\n", model.error().reason.c_str());
        return 1;
    }
    const uint32_t total = synth::frame_count(options);
    const auto begin = std::chrono::steady_clock::now();
    Progress progress("headon synth: frame", total);
    options.progress = [&](uint32_t done, uint32_t count) {
        progress.set_total(count);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
        progress.update(done, "(%.1f s, %.2f s/frame)", s, s / done);
    };
    std::fprintf(stderr, "headon synth: actor %llu, %s, %u frames at %g fps, %s -> %s\n", (unsigned long long)options.seed,
                 synth::scenario_name(options.scenario), total, options.fps, options.sensor.name.c_str(), out->c_str());
    auto report = synth::write_synthetic_sequence(*gpu, *model, options);
    if (!report) {
        progress.end_line();
        std::fprintf(stderr, "headon synth: %s\n", report.error().reason.c_str());
        return 1;
    }
    std::printf("wrote %s: %u frames in %.1f s (set-up %.1f s; per frame: render %.1f ms of which GPU passes %.1f ms, "
                "posing %.1f ms, sensor %.1f ms, writing %.1f ms)\n",
                out->c_str(), report->frames, report->seconds, report->setup_seconds, report->render_ms, report->gpu_ms,
                report->pose_ms, report->sensor_ms, report->write_ms);
    if (contact_sheet) std::printf("contact sheet %s\n", contact_sheet->c_str());
    if (json_path) {
        nlohmann::json j = {{"frames", report->frames},       {"seconds", report->seconds},
                            {"setup_seconds", report->setup_seconds}, {"render_ms", report->render_ms},
                            {"gpu_ms", report->gpu_ms},       {"pose_ms", report->pose_ms},
                            {"sensor_ms", report->sensor_ms}, {"write_ms", report->write_ms},
                            {"device", gpu->info().name},     {"validation_messages", gpu->validation_message_count()}};
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon synth: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return gpu->validation_message_count() ? 1 : 0;
}

}  // namespace headon::cli
