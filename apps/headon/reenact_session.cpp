#include "apps/headon/reenact_session.h"

#include <cstdio>
#include <cstring>

#include <opencv2/imgproc.hpp>

#include "apps/headon/face_model_source.h"
#include "apps/headon/source_camera.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace fs = std::filesystem;

int read_reenact_options(Args& args, const char* command, ReenactOptions& options) {
    options.rig_dir = args.value("--rig");
    options.source_dir = args.value("--source");
    options.face_model_path = args.value("--face-model");
    options.ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    options.landmarks = args.value("--landmarks").value_or("dlib");
    options.frame_limit = args.integer("--frames", 1, 10'000'000);
    options.rgb_only = args.flag("--rgb-only");
    options.params.smoothing = args.flag("--smooth");
    options.params.toggles.torso = !args.flag("--no-torso");
    options.params.toggles.head = !args.flag("--no-head");
    options.params.toggles.expression = !args.flag("--no-expression");
    options.params.gaze = !args.flag("--no-gaze");
    options.params.mouth = !args.flag("--no-mouth");
    const std::string reference = args.value("--reference").value_or("frontal");
    if (options.landmarks != "dlib" && options.landmarks != "truth") {
        std::fprintf(stderr, "headon %s: --landmarks must be dlib or truth, not %s\n", command, quoted(fs::path(options.landmarks)).c_str());
        return 2;
    }
    if (reference == "frontal") options.params.reference = reenact::TransferReference::target_frontal;
    else if (reference == "source") options.params.reference = reenact::TransferReference::source_aligned;
    else {
        std::fprintf(stderr, "headon %s: --reference must be frontal or source, not %s\n", command, quoted(fs::path(reference)).c_str());
        return 2;
    }
    return 0;
}

Result<ReenactSession> ReenactSession::open(gpu::Context& context, const ReenactOptions& options, const char* command) {
    ReenactSession s;
    auto rig = io::open_rig_bundle(*options.rig_dir);
    if (!rig) return rig.error();
    s.rig = std::make_unique<io::RigBundle>(std::move(*rig));
    const fs::path source_path(*options.source_dir);
    s.source_name = "the source " + quoted(source_path);
    if (fs::is_regular_file(source_path)) {
        // A video file: RGB-only, frames read in order.
        s.video = std::make_unique<cv::VideoCapture>(source_path.string());
        if (!s.video->isOpened()) return make_error(s.source_name + " is not a video OpenCV can read");
        const int w = int(s.video->get(cv::CAP_PROP_FRAME_WIDTH)), h = int(s.video->get(cv::CAP_PROP_FRAME_HEIGHT));
        if (w <= 0 || h <= 0) return make_error(s.source_name + ": the video has no frame size");
        s.source_camera = assumed_webcam(w, h);
        s.rgb_only = s.assumed_intrinsics = true;
        const double count = s.video->get(cv::CAP_PROP_FRAME_COUNT);
        s.frame_count = count > 0 ? size_t(count) : size_t(10'000'000);
        s.source_fps = s.video->get(cv::CAP_PROP_FPS);
    } else {
        auto source = io::open_sequence(source_path);
        if (!source) return source.error();
        s.source = std::make_unique<io::Sequence>(std::move(*source));
        auto chosen = choose_source_camera(s.source->info, options.rgb_only, s.source_name);
        if (!chosen) return chosen.error();
        s.source_camera = chosen->camera;
        s.rgb_only = chosen->rgb_only;
        s.assumed_intrinsics = chosen->assumed_intrinsics;
        if (s.source->frames.empty()) return make_error(s.source_name + " has no frames");
        s.frame_count = s.source->frames.size();
        if (s.source->frames.size() > 1)
            s.source_fps = 1e6 * double(s.source->frames.size() - 1) /
                           double(s.source->frames.back().timestamp_us - s.source->frames.front().timestamp_us);
    }
    if (options.frame_limit) s.frame_count = std::min(s.frame_count, size_t(*options.frame_limit));

    auto model = load_or_convert_face_model(options.face_model_path, options.ict, command);
    if (!model) return model.error();
    s.model = std::make_unique<face::FaceModel>(std::move(*model));
    auto model_gpu = face::FaceModelGpu::create(context, *s.model);
    if (!model_gpu) return model_gpu.error();
    s.model_gpu = std::make_unique<face::FaceModelGpu>(std::move(*model_gpu));
    reenact::ReenactParams params = options.params;
    params.tracking.rgb_only = s.rgb_only;
    params.toggles.head_translation = !s.rgb_only;  // motion_transfer.h: RGB-only depth is not to be trusted
    if (s.source && s.source->info.depth) params.tracking.face.depth.depth_scale = float(s.source->info.depth->unit_m);
    auto reenactor = reenact::Reenactor::create(context, *s.model, *s.model_gpu, *s.rig, s.source_camera, params);
    if (!reenactor) return reenactor.error();
    s.reenactor = std::move(*reenactor);

    if (options.landmarks == "truth") {
        if (!s.source) return make_error("--landmarks truth needs a sequence with ground truth, not a video");
        auto truth = facetrack::read_face_truth(*s.source, s.model->expression_count);
        if (!truth) return truth.error();
        s.truth = std::move(*truth);
    } else {
        auto detector = landmarks::make_dlib_detector();
        if (!detector) return detector.error();
        s.detector = std::move(*detector);
        s.landmark_tracker.emplace(*s.detector);
    }
    return s;
}

Result<SourceInput> ReenactSession::read(size_t index) {
    SourceInput in;
    if (video) {
        cv::Mat bgr;
        if (!video->read(bgr) || bgr.empty())
            return make_error(source_name + " ends at frame " + std::to_string(index) + " (its header promised " +
                              std::to_string(frame_count) + ")");
        cv::Mat rgb;
        cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
        in.colour = Image<glm::u8vec3>(rgb.cols, rgb.rows);
        std::memcpy(in.colour.pixels.data(), rgb.data, in.colour.pixels.size() * sizeof(glm::u8vec3));
    } else {
        auto frame = io::read_frame(*source, index, {.color = true, .depth = !rgb_only});
        if (!frame) return frame.error();
        in.colour = std::move(frame->color);
        in.depth_mm = std::move(frame->depth_raw);
    }
    if (landmark_tracker) {
        if (auto face = landmark_tracker->next(landmarks::to_grey(in.colour))) in.landmarks = face->points;
    } else {
        in.landmarks = truth[index].landmarks_2d;
    }
    return in;
}

nlohmann::ordered_json reenact_line(const reenact::ReenactedFrame& frame) {
    nlohmann::ordered_json line = vbr::render_params_json(frame.params);
    nlohmann::ordered_json r;
    r["face_tracked"] = frame.face_tracked;
    if (!frame.face_tracked) r["face_lost"] = frame.lost_reason;
    r["head_residual_mm"] = 1000.0 * frame.transfer.head_residual_m;
    r["face_turn_error_deg"] = frame.transfer.face_turn_error_deg;
    r["mouth_inserted"] = frame.mouth_inserted;
    r["eyes_inserted"] = frame.eyes_inserted;
    r["tracking_ms"] = frame.times.tracking_ms;
    r["transfer_ms"] = frame.times.transfer_ms;
    r["synthesis_ms"] = frame.times.synthesis_ms;
    line["reenact"] = r;
    return line;
}

void StageTotals::add(const reenact::ReenactedFrame& frame) {
    ++frames;
    face_lost += frame.face_tracked ? 0 : 1;
    sum.tracking_ms += frame.times.tracking_ms;
    sum.tracking_face_gpu_ms += frame.times.tracking_face_gpu_ms;
    sum.transfer_ms += frame.times.transfer_ms;
    sum.synthesis_ms += frame.times.synthesis_ms;
    sum.synthesis_gpu_ms += frame.times.synthesis_gpu_ms;
}

nlohmann::json StageTotals::json() const {
    const double n = double(std::max<size_t>(1, frames));
    return {{"frames", frames},
            {"face_lost_frames", face_lost},
            {"ms_per_frame", sum.total_ms() / n},
            {"tracking_ms", sum.tracking_ms / n},
            {"tracking_face_gpu_ms", sum.tracking_face_gpu_ms / n},
            {"transfer_ms", sum.transfer_ms / n},
            {"synthesis_ms", sum.synthesis_ms / n},
            {"synthesis_gpu_ms", sum.synthesis_gpu_ms / n}};
}

std::string StageTotals::summary() const {
    const double n = double(std::max<size_t>(1, frames));
    char text[256];
    std::snprintf(text, sizeof text, "%.0f ms per frame (tracking %.0f, transfer %.1f, synthesis %.0f), face lost in %zu",
                  sum.total_ms() / n, sum.tracking_ms / n, sum.transfer_ms / n, sum.synthesis_ms / n, face_lost);
    return text;
}

}  // namespace headon::cli
