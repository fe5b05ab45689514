// `headon reenact --rig RIGDIR --source DIR --out OUT.mp4|DIR [options]`: the target of a rig does
// what the source does (issue 12): the source tracked, its motion transferred onto the rig, the
// target re-rendered by video-based rendering (compute/reenact/reenactor.h).
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/picture_file.h"
#include "apps/headon/progress.h"
#include "apps/headon/reenact_session.h"
#include "engine/io/atomic_file.h"
#include "engine/io/frame_sink.h"
#include "engine/io/image_mat.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace fs = std::filesystem;

namespace {

void print_reenact_help() {
    std::puts(
        "usage: headon reenact --rig RIGDIR --source DIR|VIDEO --out OUT.mp4|DIR [options]\n"
        "\n"
        "The rig's target does what the source does: the source's head pose, torso, expression and gaze\n"
        "are tracked, carried onto the target's skeleton and blendshapes, and the target's video is\n"
        "re-rendered (video-based rendering), the source's mouth interior and the gaze class's eyes\n"
        "blended in (Poisson).\n"
        "\n"
        "  --rig RIGDIR          the target's rig (`headon calibrate`)\n"
        "  --source DIR|VIDEO    the source: a sequence (RGB-D with registered colour and depth, or RGB only),\n"
        "                        or a video file (RGB only, a 60 deg horizontal field of view assumed)\n"
        "  --rgb-only            track an RGB-D source from its colour alone (as a webcam would be)\n"
        "  --out OUT.mp4|DIR     the reenacted video (or PNG frames); on a bad source frame it holds every\n"
        "                        frame before it\n"
        "  --side-by-side        the video shows the source (scaled to the output's height) | the target\n"
        "  --picture PNG         three frames, source | target, as one picture\n"
        "  --params-out FILE     the transferred parameters, one line per frame (docs/formats.md \"Reenactment output\")\n"
        "  --json FILE           per stage times, lost frames\n"
        "  --frames N            only the first N source frames\n"
        "  --fps F               the video's frame rate (default: the source's, else 30)\n"
        "  --smooth              temporal smoothing of the transferred motion (one frame of latency)\n"
        "  --reference frontal|source   where the target stands when the source is at its first frame:\n"
        "                        its own frontal frame (default) or placed on the source (self-reenactment)\n"
        "  --no-torso --no-head --no-expression --no-gaze --no-mouth   leave that part of the target as it is\n"
        "                        (the mouth: the source's mouth interior, Poisson-blended into the target's)\n"
        "  --landmarks dlib|truth   the source's 68 landmarks (default dlib)\n"
        "  --face-model FILE     the converted face model (else --ict TARBALL is converted, ~20 s)");
}

int fail(const std::string& reason) {
    std::fprintf(stderr, "headon reenact: %s\n", reason.c_str());
    return 1;
}

// Three frames spread over the run (a quarter, half and three quarters in), source | target each.
struct PictureFrames {
    std::vector<size_t> wanted;
    std::vector<cv::Mat> rows;
};

}  // namespace

int run_reenact(Args& args) {
    if (args.flag("--help")) {
        print_reenact_help();
        return 0;
    }
    ReenactOptions options;
    if (int bad = read_reenact_options(args, "reenact", options)) return bad;
    auto out_path = args.value("--out");
    auto picture_path = args.value("--picture");
    auto params_path = args.value("--params-out");
    auto json_path = args.value("--json");
    const bool side_by_side = args.flag("--side-by-side");
    const std::optional<double> fps_option = args.number("--fps", NumberRange::above(0.0, 240.0, "frames per second"));
    auto gpu = open_gpu(args, "reenact");
    if (!args.finish("reenact")) return 2;
    if (!options.rig_dir || !options.source_dir || !out_path) {
        std::fprintf(stderr, "headon reenact: --rig RIGDIR, --source DIR and --out OUT are required\n");
        print_reenact_help();
        return 2;
    }
    if (!gpu) return 1;
    auto session = ReenactSession::open(*gpu, options, "reenact");
    if (!session) return fail(session.error().reason);
    if (session->assumed_intrinsics)
        std::printf("%s has no colour intrinsics: assuming a 60 deg horizontal field of view (fx = fy = %.1f)\n",
                    session->source_name.c_str(), session->source_camera.fx);
    const io::RigBundle& rig = session->reenactor->rig();
    const Intrinsics& source_camera = session->source_camera;
    const int width = rig.colour.width, height = rig.colour.height;
    const int source_width = side_by_side ? int(std::lround(double(source_camera.width) * height / source_camera.height)) : 0;
    const double fps = fps_option.value_or(session->source_fps > 0 ? session->source_fps : 30.0);
    auto sink = io::FrameSink::create(*out_path, fps, width + source_width, height);
    if (!sink) return fail(sink.error().reason);

    const size_t frames = session->frame_count;
    PictureFrames picture{{frames / 4, frames / 2, (3 * frames) / 4}, {}};
    std::ostringstream lines;
    StageTotals totals;
    Progress progress("headon reenact: frame", frames);
    std::string stopped;  // why the source ended early
    auto emit = [&](const reenact::ReenactedFrame& done, const Image<glm::u8vec3>& source_colour) -> Result<void> {
        const cv::Mat target = io::mat_view(done.colour);
        cv::Mat shown = target;
        if (side_by_side || picture_path) {
            cv::Mat source;
            cv::resize(io::mat_view(source_colour), source, {int(std::lround(double(source_colour.width) * height / source_colour.height)), height});
            cv::Mat both;
            cv::hconcat(source, target, both);
            if (side_by_side) shown = both;
            if (picture_path && std::find(picture.wanted.begin(), picture.wanted.end(), done.source_frame) != picture.wanted.end() &&
                picture.rows.size() < picture.wanted.size())
                picture.rows.push_back(both.clone());
        }
        Image<glm::u8vec3> written(shown.cols, shown.rows);
        std::memcpy(written.pixels.data(), shown.data, written.pixels.size() * sizeof(glm::u8vec3));
        if (auto ok = sink->write(written); !ok) return ok.error();
        totals.add(done);
        lines << reenact_line(done).dump() << '\n';
        progress.update(totals.frames, "face %s, %.0f ms (tracking %.0f, synthesis %.0f)", done.face_tracked ? "tracked" : "lost",
                        done.times.total_ms(), done.times.tracking_ms, done.times.synthesis_ms);
        return {};
    };
    // With smoothing a frame goes out one source frame late: keep the source colour it goes with.
    std::deque<Image<glm::u8vec3>> held;
    for (size_t f = 0; f < frames; ++f) {
        auto input = session->read(f);
        if (!input) {
            stopped = input.error().reason;
            break;
        }
        held.push_back(input->colour);
        auto done = session->reenactor->next(f, input->colour, input->depth_mm, input->landmarks);
        if (!done) return fail(done.error().reason);
        if (!*done) continue;
        if (auto ok = emit(**done, held.front()); !ok) return fail(ok.error().reason);
        held.pop_front();
    }
    auto last = session->reenactor->finish();
    if (!last) return fail(last.error().reason);
    if (*last)
        if (auto ok = emit(**last, held.front()); !ok) return fail(ok.error().reason);
    progress.end_line();
    if (gpu->validation_message_count()) return fail(std::to_string(gpu->validation_message_count()) + " validation message(s)");
    // Whatever was reenacted is kept, also when the source ended early.
    if (auto ok = sink->finish(); !ok) return fail(ok.error().reason);
    if (params_path)
        if (auto ok = io::write_file_atomic(*params_path, lines.str()); !ok) return fail("--params-out: " + ok.error().reason);
    if (picture_path && !picture.rows.empty()) {
        cv::Mat sheet, bgr;
        cv::vconcat(picture.rows, sheet);
        cv::cvtColor(sheet, bgr, cv::COLOR_RGB2BGR);
        if (auto ok = write_picture_png(*picture_path, bgr); !ok) return fail("--picture: " + ok.error().reason);
    }
    nlohmann::json report = totals.json();
    report["source_frames"] = frames;
    if (!stopped.empty()) report["stopped"] = stopped;
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    std::printf("reenacted %zu frames into %s: %s\n", totals.frames, out_path->c_str(), totals.summary().c_str());
    if (totals.face_lost)
        std::printf("the source's face was not found in %zu of %zu frames: the target holds its last pose there%s\n", totals.face_lost,
                    totals.frames, totals.face_lost == totals.frames ? " (here: its reference pose throughout)" : "");
    if (picture_path && !picture.rows.empty()) std::printf("picture: %s\n", picture_path->c_str());
    if (!stopped.empty())
        return fail(stopped + " (the source ends there: " + std::to_string(totals.frames) + " frames written to " + *out_path + ")");
    return 0;
}

}  // namespace headon::cli
