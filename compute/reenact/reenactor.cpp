#include "compute/reenact/reenactor.h"

#include <chrono>

#include "compute/reenact/body_alignment.h"
#include "engine/util/pixel_packing.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

Result<std::unique_ptr<Reenactor>> Reenactor::create(gpu::Context& context, const face::FaceModel& model,
                                                     face::FaceModelGpu& model_gpu, const io::RigBundle& rig,
                                                     const Intrinsics& source_camera, const ReenactParams& params) {
    if (rig.mesh.morphs.target_count() != model.expression_count)
        return make_error(quoted(rig.dir / "rig.glb") + " has " + std::to_string(rig.mesh.morphs.target_count()) +
                          " morph targets, the face model " + std::to_string(model.expression_count) + " expressions");
    auto transfer = MotionTransfer::create(rig, params.reference, params.toggles);
    if (!transfer) return transfer.error();
    std::unique_ptr<Reenactor> r(new Reenactor(context, rig, params, std::move(*transfer)));
    r->m_source_camera = source_camera;
    auto tracker = facetrack::SourceTracker::create(context, model, model_gpu, source_camera, params.tracking);
    if (!tracker) return tracker.error();
    r->m_tracker = std::move(*tracker);
    if (params.gaze && !rig.eyes_dir.empty()) {
        auto classes = gaze::load_gaze_classes(rig.eyes_dir / "eyes.json");
        if (!classes) return classes.error();
        r->m_tracker->set_gaze_classes(std::move(*classes));
    }
    auto renderer = vbr::Renderer::create(context, r->m_rig);
    if (!renderer) return renderer.error();
    r->m_renderer = std::move(*renderer);
    const bool eyes = params.gaze && !rig.eyes_dir.empty();
    if (params.mouth || eyes) {
        auto face = TargetFace::create(model, r->m_rig);
        if (!face) return face.error();
        r->m_target_face = std::move(*face);
    }
    if (eyes) {
        auto inserted = EyeInsertion::create(context, r->m_rig, params.eye_insertion);
        if (!inserted) return inserted.error();
        r->m_eyes = std::move(*inserted);
    }
    if (params.mouth) {
        auto mouth = MouthInsertion::create(context, uint32_t(rig.colour.width), uint32_t(rig.colour.height), params.mouth_insertion);
        if (!mouth) return mouth.error();
        r->m_mouth = std::move(*mouth);
    }
    return r;
}

Result<std::optional<ReenactedFrame>> Reenactor::next(size_t index, const Image<glm::u8vec3>& colour,
                                                      const Image<uint16_t>& depth_mm,
                                                      const std::optional<landmarks::LandmarkPoints>& points) {
    ReenactedFrame frame;
    frame.source_frame = index;
    auto start = std::chrono::steady_clock::now();
    auto tracked = m_tracker->track(colour, depth_mm, points);
    if (!tracked) return tracked.error();
    frame.times.tracking_ms = ms_since(start);
    frame.times.tracking_face_gpu_ms = tracked->face.gpu_ms;
    frame.times.face_ms = tracked->face.wall_ms;
    frame.times.body_ms = tracked->torso_ms;
    frame.times.gaze_ms = tracked->gaze_ms;
    frame.tracking_pass_ms = tracked->face.pass_ms;
    frame.face_tracked = tracked->face.tracked;
    frame.lost_reason = tracked->face.lost_reason;

    start = std::chrono::steady_clock::now();
    SourceMotion motion{.face_tracked = tracked->face.tracked,
                        .head_to_camera = tracked->face.model_to_camera,
                        .expression = tracked->face.expression};
    if (tracked->torso && !tracked->torso->lost) motion.torso_from_rest = tracked->torso->camera_from_rest;
    if (m_params.reference == TransferReference::source_aligned && motion.face_tracked && !m_transfer.referenced() &&
        !depth_mm.pixels.empty()) {  // RGB-only: the torso is carried with the head
        const glm::dmat4 starts[] = {m_transfer.frontal_torso(), m_transfer.frontal_torso_on(motion.head_to_camera)};
        auto aligned = align_target_torso(m_context, m_rig, m_source_camera, depth_mm, starts);
        if (!aligned) return aligned.error();
        motion.aligned_torso = aligned->torso;
    }
    frame.transfer = m_transfer.next(motion);
    frame.params.frame = index;
    frame.params.pose = frame.transfer.pose;
    if (m_params.gaze && tracked->gaze) {
        if (tracked->gaze->closed) frame.params.eyes_closed = true;
        else if (tracked->gaze->valid) frame.params.gaze_class = tracked->gaze->gaze_class;
    }
    Pending pending;
    if (m_mouth && points) {
        pending.source_lips = inner_lips(*points);
        pending.source = colour;
    }
    frame.times.transfer_ms = ms_since(start);
    const vbr::FrameParams params = frame.params;
    pending.frame = std::move(frame);
    m_pending.push_back(std::move(pending));
    // With smoothing the frame before this one is ready (none after the first); without, this one.
    return render_next(m_params.smoothing ? m_smoother.push(params) : std::optional<vbr::FrameParams>(params));
}

Result<std::optional<ReenactedFrame>> Reenactor::finish() { return render_next(m_smoother.finish()); }

Result<std::optional<ReenactedFrame>> Reenactor::render_next(const std::optional<vbr::FrameParams>& ready) {
    if (!ready || m_pending.empty()) return std::optional<ReenactedFrame>();
    Pending out = std::move(m_pending.front());
    m_pending.pop_front();
    out.frame.params = *ready;
    auto rendered = render(std::move(out));
    if (!rendered) return rendered.error();
    return std::optional<ReenactedFrame>(std::move(*rendered));
}

Result<ReenactedFrame> Reenactor::render(Pending pending) {
    ReenactedFrame& frame = pending.frame;
    const auto start = std::chrono::steady_clock::now();
    vbr::FramePasses post;
    if (m_mouth && !pending.source_lips) m_mouth->skip();
    if (m_target_face && (m_eyes || (m_mouth && pending.source_lips))) {
        // The face where the renderer draws it: its skinned vertices' motion, not the head joint's.
        const glm::dmat4 face_motion = m_transfer.skinned_face_motion(frame.params.pose);
        const landmarks::LandmarkPoints target = m_target_face->landmarks(face_motion, frame.params.pose.expression);
        post = [&, face_motion, target](graph::FrameGraph& graph, graph::BufferHandle frame_words) {
            if (m_mouth && pending.source_lips) {
                const LipPolygon target_lips = inner_lips(target);
                std::vector<uint32_t> source_words;
                pack_rgba_words(pending.source, source_words);
                const graph::BufferHandle source = graph.upload_new_buffer("reenact.source_words", source_words.data(),
                                                                           source_words.size() * sizeof(uint32_t));
                const graph::BufferHandle out = m_mouth->add(graph, frame_words, source, uint32_t(pending.source.width),
                                                             uint32_t(pending.source.height), target_lips, *pending.source_lips);
                frame.mouth_inserted = out != frame_words;
                frame_words = out;
            }
            if (m_eyes) {
                const graph::BufferHandle out = m_eyes->add(graph, frame_words, m_rig.depth_to_colour * face_motion,
                                                            frame.params.gaze_class, frame.params.eyes_closed, target);
                frame.eyes_inserted = out != frame_words;
                frame_words = out;
            }
            return frame_words;
        };
    }
    auto rendered = m_renderer->render(m_pool, frame.params.pose, vbr::RenderMode::video, false, m_params.output_depth, post);
    if (!rendered) return make_error("frame " + std::to_string(frame.source_frame) + ": " + rendered.error().reason);
    frame.colour = std::move(rendered->colour);
    frame.depth_mm = std::move(rendered->depth_mm);
    frame.synthesis_profile = rendered->profile;
    frame.times.synthesis_gpu_ms = rendered->profile.total_ms();
    frame.times.compositing_gpu_ms = rendered->profile.stage_ms("reenact.") + rendered->profile.stage_ms("eyes.");
    frame.times.synthesis_ms = ms_since(start);
    return std::move(frame);
}

}  // namespace headon::reenact
