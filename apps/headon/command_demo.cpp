// `headon demo [--out DIR] [--target SEED] [--source SEED] [--video FILE] [--frames N]`: the README's
// main job — the whole reenactment on a fresh machine, from nothing but the ICT model in ../shared:
// a synthetic target actor recorded (body turn, eye calibration, the empty scene) and calibrated
// into a rig, a synthetic source actor's performance and a real portrait video (RGB only) reenacted
// onto it, each as an mp4 (source | target) and a picture of three frames. Each step is the command
// a user would run (printed before it runs) and is skipped when its output is already there, so an
// interrupted demo resumes where it stopped.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/headon/commands.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace fs = std::filesystem;

namespace {

void print_demo_help() {
    std::puts(
        "usage: headon demo [--out DIR] [--target SEED] [--source SEED] [--video FILE] [--frames N]\n"
        "  the whole reenactment from scratch (a few minutes on 2 cores with lavapipe):\n"
        "  --out DIR        where everything goes (default demo/); steps whose output exists are skipped\n"
        "  --target SEED    the synthetic target actor (default 1)\n"
        "  --source SEED    the synthetic source actor (default 2)\n"
        "  --video FILE     a real portrait video as an RGB-only source (default ../shared/data/video/d12.mp4;\n"
        "                   \"none\" skips it)\n"
        "  --frames N       frames of each reenactment, 1 .. 100000 (default 90)");
}

// One step: prints the command line, runs it in this process.
int step(const char* name, std::vector<std::string> words, const fs::path& output) {
    if (fs::exists(output)) {
        std::printf("[demo] %s: %s is there, skipped\n", name, output.c_str());
        return 0;
    }
    std::string line = "headon";
    for (const std::string& w : words) line += " " + w;
    std::printf("[demo] %s: %s\n", name, line.c_str());
    std::fflush(stdout);
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    const std::string command = words.front();
    Args args(int(argv.size()) - 1, argv.data() + 1, command);
    int status = 2;
    if (command == "model") status = run_model(args);
    else if (command == "synth") status = run_synth(args);
    else if (command == "calibrate") status = run_calibrate(args);
    else if (command == "reenact") status = run_reenact(args);
    if (status != 0) std::fprintf(stderr, "headon demo: the step \"%s\" failed (exit %d): %s\n", name, status, line.c_str());
    return status;
}

}  // namespace

int run_demo(Args& args) {
    if (args.flag("--help")) {
        print_demo_help();
        return 0;
    }
    const fs::path out = args.value("--out").value_or("demo");
    const int target = args.integer("--target", 1, 0, 1'000'000);
    const int source = args.integer("--source", 2, 0, 1'000'000);
    const std::string video = args.value("--video").value_or(std::string(HEADON_SHARED_DIR) + "/data/video/d12.mp4");
    const int frames = args.integer("--frames", 90, 1, 100'000);
    if (!args.finish("demo")) return 2;
    if (target == source) {
        std::fprintf(stderr, "headon demo: --target and --source must be different actors (both %d)\n", target);
        return 2;
    }
    std::error_code ec;
    fs::create_directories(out, ec);
    if (ec) {
        std::fprintf(stderr, "headon demo: cannot create %s: %s\n", quoted(out).c_str(), ec.message().c_str());
        return 1;
    }
    const std::string dir = out.string(), model = dir + "/face_model.glb", t = std::to_string(target), s = std::to_string(source);
    const std::string actor = dir + "/target" + t, n = std::to_string(frames);
    // The calibration recipe of docs/accuracy.md "Rig", with the eye protocol at 3 frames per second.
    const std::vector<std::tuple<const char*, std::vector<std::string>, std::string>> steps = {
        {"convert the ICT face model", {"model", "convert", "--ict", std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz", "--out", model}, model},
        {"record the target turning", {"synth", "--actor", t, "--scenario", "body-calibration", "--frames", "100", "--out", actor + "/body", "--face-model", model}, actor + "/body"},
        {"record the target's eyes", {"synth", "--actor", t, "--scenario", "eye-calibration", "--frames", "60", "--fps", "3", "--out", actor + "/eyes", "--face-model", model}, actor + "/eyes"},
        {"record the empty scene", {"synth", "--actor", t, "--scenario", "background", "--frames", "5", "--out", actor + "/background", "--face-model", model}, actor + "/background"},
        {"calibrate the target's rig", {"calibrate", "--body", actor + "/body", "--eyes", actor + "/eyes", "--background", actor + "/background", "--out", dir + "/rig", "--face-model", model}, dir + "/rig"},
        {"record the source's performance", {"synth", "--actor", s, "--scenario", "performance", "--frames", n, "--out", dir + "/source" + s, "--face-model", model}, dir + "/source" + s},
        {"reenact the target by the source", {"reenact", "--rig", dir + "/rig", "--source", dir + "/source" + s, "--out", dir + "/reenacted.mp4", "--side-by-side", "--picture", dir + "/reenacted.png", "--face-model", model}, dir + "/reenacted.mp4"},
    };
    for (const auto& [name, words, output] : steps)
        if (int status = step(name, words, output)) return status;
    if (video != "none")
        if (int status = step("reenact the target by a real video (RGB only)",
                              {"reenact", "--rig", dir + "/rig", "--source", video, "--frames", n, "--out", dir + "/video.mp4", "--side-by-side",
                               "--picture", dir + "/video.png", "--face-model", model},
                              dir + "/video.mp4"))
            return status;
    std::printf("\nthe demo is in %s:\n  %s/reenacted.mp4, %s/reenacted.png   actor %s driven by actor %s (source | target)\n", dir.c_str(),
                dir.c_str(), dir.c_str(), t.c_str(), s.c_str());
    if (video != "none") std::printf("  %s/video.mp4, %s/video.png           actor %s driven by %s\n", dir.c_str(), dir.c_str(), t.c_str(), video.c_str());
    return 0;
}

}  // namespace headon::cli
