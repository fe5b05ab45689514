#include "apps/headon/reenact_session.h"

#include <cstdio>

#include "apps/headon/face_model_source.h"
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
    auto source = io::open_sequence(*options.source_dir);
    if (!source) return source.error();
    s.source = std::make_unique<io::Sequence>(std::move(*source));
    const io::SequenceInfo& info = s.source->info;
    const std::string named = "the source " + quoted(fs::path(*options.source_dir));
    if (!info.depth || !info.depth->calibration || !info.color)
        return make_error(named + " needs colour and calibrated depth (an RGB-only source is not supported yet)");
    s.source_camera = info.depth->calibration->pinhole;
    const bool registered = info.color->calibration && info.color->width == s.source_camera.width &&
                            info.color->height == s.source_camera.height && info.depth_to_color &&
                            *info.depth_to_color == glm::dmat4(1.0);
    if (!registered) return make_error(named + ": its colour and depth are not one camera (register them first)");
    if (s.source->frames.empty()) return make_error(named + " has no frames");
    s.frame_count = std::min(s.source->frames.size(), size_t(options.frame_limit.value_or(int64_t(s.source->frames.size()))));
    if (s.source->frames.size() > 1)
        s.source_fps = 1e6 * double(s.source->frames.size() - 1) /
                       double(s.source->frames.back().timestamp_us - s.source->frames.front().timestamp_us);

    auto model = load_or_convert_face_model(options.face_model_path, options.ict, command);
    if (!model) return model.error();
    s.model = std::make_unique<face::FaceModel>(std::move(*model));
    auto model_gpu = face::FaceModelGpu::create(context, *s.model);
    if (!model_gpu) return model_gpu.error();
    s.model_gpu = std::make_unique<face::FaceModelGpu>(std::move(*model_gpu));
    reenact::ReenactParams params = options.params;
    params.tracking.face.depth.depth_scale = float(info.depth->unit_m);
    auto reenactor = reenact::Reenactor::create(context, *s.model, *s.model_gpu, *s.rig, s.source_camera, params);
    if (!reenactor) return reenactor.error();
    s.reenactor = std::move(*reenactor);

    if (options.landmarks == "truth") {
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
    auto frame = io::read_frame(*source, index);
    if (!frame) return frame.error();
    SourceInput in{std::move(frame->color), std::move(frame->depth_raw), std::nullopt};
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
