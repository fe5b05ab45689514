// `headon bench --synth [--frames N] [--face-model FILE | --ict TARBALL] [--out DIR] [--json FILE]`:
// the time to write the 10 s body-calibration sequence (300 frames, 640×480, Xtion model) with
// all its ground truth, end to end as a user runs `headon synth`, with the per-frame split (GPU
// passes by name, CPU posing, sensor noise, PNG encoding and files). Written to a temporary folder
// that is removed afterwards unless --out is given. No peer library renders an ICT actor into a
// sequence, so there is no ratio here: the figure is the wall time on the machine it ran on.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "compute/synth/studio.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

int run_bench_synth(Args& args) {
    const int frames = args.integer("--frames", 300, 1, int(synth::k_max_frames));
    auto face_model_path = args.value("--face-model");
    std::filesystem::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto out = args.value("--out");
    auto json_path = args.value("--json");
    auto gpu = open_gpu(args, "bench");
    if (!args.finish("bench")) return 2;
    if (!gpu) return 1;
    auto model = load_or_convert_face_model(face_model_path, ict, "bench");
    if (!model) {
        std::fprintf(stderr, "headon bench: the face model: %s\n", model.error().reason.c_str());
        return 1;
    }
    const std::filesystem::path dir =
        out ? std::filesystem::path(*out)
            : std::filesystem::temp_directory_path() / ("headon-bench-synth-" + std::to_string(getpid()));
    synth::StudioOptions options;
    options.seed = 1;
    options.scenario = synth::Scenario::body_calibration;
    options.out = dir;
    options.frames = uint32_t(frames);
    options.overwrite = out.has_value();
    Progress progress("headon bench: synth frame", options.frames);
    options.progress = [&](uint32_t done, uint32_t) { progress.update(done); };
    auto report = synth::write_synthetic_sequence(*gpu, *model, options);
    progress.end_line();
    if (!out) {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
    if (!report) {
        std::fprintf(stderr, "headon bench: %s\n", report.error().reason.c_str());
        return 1;
    }
    std::printf("synth body-calibration, %u frames 640x480 on %s: %.1f s in all (%.1f s set-up, %.0f ms per frame)\n",
                report->frames, gpu->info().name.c_str(), report->seconds, report->setup_seconds,
                1000.0 * (report->seconds - report->setup_seconds) / report->frames);
    std::printf("  per frame: frame graph %.1f ms (GPU passes %.1f ms), posing %.1f ms, sensor %.1f ms, writing %.1f ms\n",
                report->render_ms, report->gpu_ms, report->pose_ms, report->sensor_ms, report->write_ms);
    for (const auto& [name, ms] : report->pass_ms) std::printf("  %-40s %8.2f ms\n", name.c_str(), ms);
    if (json_path) {
        nlohmann::json j = {{"frames", report->frames},       {"seconds", report->seconds},
                            {"setup_seconds", report->setup_seconds}, {"render_ms", report->render_ms},
                            {"gpu_ms", report->gpu_ms},       {"pose_ms", report->pose_ms},
                            {"sensor_ms", report->sensor_ms}, {"write_ms", report->write_ms},
                            {"pass_ms", report->pass_ms},     {"device", gpu->info().name}};
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon bench: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
