// `headon`: the command-line tool. Each subcommand lives in its own file (command_*.cpp).
#include <cstdio>
#include <cstring>
#include <string>

#include "apps/headon/commands.h"

namespace {
void print_usage() {
    std::puts(
        "usage: headon <command> [options]\n"
        "\n"
        "commands:\n"
        "  devices                      list Vulkan devices and what they offer\n"
        "  conformance [--json FILE]    check every GPU kernel against its CPU reference\n"
        "  odometry --sequence DIR      RGB-D odometry against ground truth (see `headon odometry --help`)\n"
        "  bench [--tsdf|--synth|--capture]   per-pass GPU times and peer libraries on the same input\n"
        "                               (see `headon bench --help`)\n"
        "  convert --from KIND SRC --out DIR   dataset → sequence folder (see `headon convert --help`)\n"
        "  model convert --ict PATH --out FILE.glb   convert the ICT Face Model (see `headon model --help`)\n"
        "  reconstruct --sequence DIR --out MESH   TSDF fusion + marching cubes (see `headon reconstruct --help`)\n"
        "  synth --actor SEED --scenario NAME --out DIR   synthetic RGB-D actor with ground truth (see `headon synth --help`)\n"
        "  record --source SPEC --out DIR [--frames N | --seconds S]   camera/sensor/file → sequence folder\n"
        "  play DIR [--realtime] [--compare REF]   play a sequence, print rate, jitter, drops\n"
        "  fakenect-dump --from DIR --out DUMP   Kinect frames → a fakenect recording (tests)\n"
        "  landmarks --image FILE [--truth PTS] | --faces DIR | --sequence DIR   68 face landmarks, NME\n"
        "  fit-face --sequence BODY --proxy MESH.ply   the face model fitted to the proxy (see `headon fit-face --help`)\n"
        "  skeleton --sequence BODY --proxy MESH.ply --fit FIT.json   joints, skinning weights, part masks (see `headon skeleton --help`)\n"
        "  segment --sequence DIR --proxy MESH.ply --background DIR --out MASKDIR   space-time foreground masks\n"
        "  eyes --sequence EYES --proxy MESH.ply --out EYEDIR   head poses, gaze classes, eye textures (see `headon eyes --help`)\n"
        "  transfer --proxy MESH.ply --fit FIT.json   the face model's expressions carried onto the proxy (see `headon transfer --help`)\n"
        "  calibrate --body DIR --eyes DIR --background DIR --out RIGDIR   the target actor's rig (see `headon calibrate --help`)\n"
        "  rig inspect RIGDIR [--pictures DIR]   a rig bundle's summary and pictures\n"
        "  render --rig RIGDIR (--params FILE.jsonl | --groundtruth SEQDIR) --out OUT.mp4|DIR   the target re-rendered\n"
        "  eval render --rig RIGDIR --groundtruth SEQDIR   self-reenactment against a synthetic actor's frames\n"
        "  eval gaze --sequence SEQDIR [--landmarks truth|dlib]   gaze and blinks against the studio's truth\n"
        "  eval torso --sequence SEQDIR [--neck truth|dlib]   the source's torso track against the truth\n"
        "  eval reenact --rig RIGDIR --source SEQDIR [--groundtruth SEQDIR]   the reenactment: self l2, output re-tracked\n"
        "  params --groundtruth SEQDIR --rig RIGDIR --out FILE.jsonl   the studio's truth as render parameters\n"
        "  track --sequence DIR [--out FILE.jsonl] [--groundtruth]   source tracking (see `headon track --help`)\n"
        "  reenact --rig RIGDIR --source DIR|VIDEO --out OUT.mp4 [--side-by-side] [--picture PNG]   the target does what the source does\n"
        "  demo [--out DIR]      the whole reenactment from scratch: a target calibrated, driven by a source and a real video\n"
        "\n"
        "common options: --device INDEX|NAME (or HEADON_DEVICE), --validation (or HEADON_VALIDATION=1)");
}
}  // namespace

int main(int argc, char** argv) {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        print_usage();
        return argc < 2 ? 2 : 0;
    }
    std::string command = argv[1];
    headon::cli::Args args(argc - 2, argv + 2, command);
    if (command == "devices") return headon::cli::run_devices(args);
    if (command == "conformance") return headon::cli::run_conformance(args);
    if (command == "odometry") return headon::cli::run_odometry(args);
    if (command == "bench") return headon::cli::run_bench(args);
    if (command == "convert") return headon::cli::run_convert(args);
    if (command == "reconstruct") return headon::cli::run_reconstruct(args);
    if (command == "model") return headon::cli::run_model(args);
    if (command == "synth") return headon::cli::run_synth(args);
    if (command == "record") return headon::cli::run_record(args);
    if (command == "play") return headon::cli::run_play(args);
    if (command == "fakenect-dump") return headon::cli::run_fakenect_dump(args);
    if (command == "landmarks") return headon::cli::run_landmarks(args);
    if (command == "fit-face") return headon::cli::run_fit_face(args);
    if (command == "skeleton") return headon::cli::run_skeleton(args);
    if (command == "segment") return headon::cli::run_segment(args);
    if (command == "eyes") return headon::cli::run_eyes(args);
    if (command == "transfer") return headon::cli::run_transfer(args);
    if (command == "calibrate") return headon::cli::run_calibrate(args);
    if (command == "rig") return headon::cli::run_rig(args);
    if (command == "render") return headon::cli::run_render(args);
    if (command == "eval") return headon::cli::run_eval(args);
    if (command == "params") return headon::cli::run_params(args);
    if (command == "track") return headon::cli::run_track(args);
    if (command == "reenact") return headon::cli::run_reenact(args);
    if (command == "demo") return headon::cli::run_demo(args);
    std::fprintf(stderr, "headon: unknown command '%s'\n", command.c_str());
    print_usage();
    return 2;
}
