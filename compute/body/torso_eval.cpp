#include "compute/body/torso_eval.h"

#include <algorithm>
#include <chrono>

#include <nlohmann/json.hpp>

#include "compute/body/torso_picture.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/landmarks/landmark_eval.h"
#include "compute/landmarks/landmark_tracker.h"
#include "engine/io/rgbd_source.h"
#include "engine/io/sequence.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"
#include "engine/util/rotation.h"
#include "engine/util/statistics.h"

namespace headon::body {

namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Landmarks found in the colour image, moved into the depth image through the two pinholes. Without
// a registration pass this ignores the cameras' baseline (a few centimetres on a Kinect: ~15 px at
// 0.85 m), which the neck gap's margin absorbs; the synthetic studio's cameras coincide.
landmarks::LandmarkPoints color_to_depth(landmarks::LandmarkPoints points, const Intrinsics& color, const Intrinsics& depth) {
    for (glm::dvec2& p : points)
        p = {depth.cx + (p.x - color.cx) * depth.fx / color.fx, depth.cy + (p.y - color.cy) * depth.fy / color.fy};
    return points;
}

}  // namespace

Result<TorsoEvaluation> evaluate_torso(gpu::Context& context, const std::filesystem::path& sequence_dir,
                                       const TorsoEvalOptions& options, const TorsoEvalProgress& progress) {
    auto sequence = io::open_sequence(sequence_dir);
    if (!sequence) return sequence.error();
    auto source = io::open_rgbd_source(sequence_dir);
    if (!source) return source.error();
    const Intrinsics depth_k = (*source)->intrinsics();
    Intrinsics color_k = depth_k;
    if (sequence->info.color && sequence->info.color->calibration) color_k = sequence->info.color->calibration->pinhole;
    std::vector<int> ids = (*source)->frame_ids();
    if (options.max_frames > 0 && int(ids.size()) > options.max_frames) ids.resize(size_t(options.max_frames));
    const std::string where = quoted(sequence_dir);
    if (int(ids.size()) <= options.params.proxy.calibration_frames)
        return make_error(where + " has " + std::to_string(ids.size()) + " frames: the proxy takes " +
                          std::to_string(options.params.proxy.calibration_frames) + " and at least one more is needed to track");

    // The colour can serve the photometric term only where it is the depth camera's.
    const bool registered = options.use_color && sequence->info.color && color_k.fx == depth_k.fx &&
                            color_k.fy == depth_k.fy && color_k.cx == depth_k.cx && color_k.cy == depth_k.cy &&
                            (!sequence->info.depth_to_color || *sequence->info.depth_to_color == glm::dmat4(1.0));
    std::unique_ptr<landmarks::LandmarkDetector> detector;
    std::optional<landmarks::LandmarkTracker> face_tracker;
    if (options.neck == NeckSource::dlib) {
        if (!sequence->info.color) return make_error(where + " has no colour stream: dlib's neck line needs one");
        auto made = landmarks::make_dlib_detector({.model_path = options.landmark_model});
        if (!made) return made.error();
        detector = std::move(*made);
        face_tracker.emplace(*detector);
    }
    auto tracker = TorsoTracker::create(context, depth_k, options.params);
    if (!tracker) return tracker.error();

    TorsoEvaluation eval;
    std::optional<NeckLine> neck;  // the last one found: a frame without a face keeps it
    std::vector<glm::dmat4> truth;
    std::vector<double> rot_err, trans_err, spread, ms;
    std::optional<glm::dmat4> first_estimate, first_truth;
    glm::dvec3 centroid_rest(0);
    std::optional<io::RgbdSourceFrame> last_frame;
    glm::dmat4 last_pose(1.0);
    for (size_t i = 0; i < ids.size(); ++i) {
        const bool with_color = options.neck == NeckSource::dlib || registered || (!options.overlay.empty() && i + 1 == ids.size());
        auto frame = (*source)->load(ids[i], with_color);
        if (!frame) return frame.error();
        const std::string at = where + ", frame " + std::to_string(ids[i]);
        const io::FrameGroundTruth& g = io::frame_groundtruth(*sequence, size_t(i));
        if (options.neck == NeckSource::truth) {
            if (!g.extra.contains("landmarks_2d")) return make_error(at + ": no 'landmarks_2d' in the ground truth (try --neck dlib)");
            auto points = landmarks::landmarks_from_json(g.extra["landmarks_2d"], at + ", 'landmarks_2d'");
            if (!points) return points.error();
            auto line = neck_line_from_landmarks(color_to_depth(*points, color_k, depth_k));
            if (!line) return make_error(at + ": " + line.error().reason);
            neck = *line;
        } else {
            std::optional<landmarks::TrackedFace> face = face_tracker->next(landmarks::to_grey(frame->color));
            if (face) {
                auto line = neck_line_from_landmarks(color_to_depth(face->points, color_k, depth_k));
                if (line) neck = *line;
            }
            if (!face) ++eval.frames_without_face;
        }
        if (!neck) {
            if (progress) progress(i + 1, ids.size());
            continue;  // no face yet: nothing to cut the torso from
        }
        if ((*tracker)->building()) {
            if (auto ok = (*tracker)->add_calibration_frame(frame->depth_mm, *neck, registered ? &frame->color : nullptr); !ok) return make_error(at + ": " + ok.error().reason);
            ++eval.calibration_frames;
            if (!(*tracker)->building()) {
                const TorsoProxy& p = (*tracker)->proxy();
                eval.proxy_vertices = p.mesh.positions.size();
                eval.proxy_triangles = p.mesh.triangles.size();
                eval.proxy_pixels = p.region.pixels;
                eval.cut_row = p.region.cut_row;
                for (const glm::vec3& v : p.mesh.positions) centroid_rest += glm::dvec3(v);
                centroid_rest /= double(p.mesh.positions.size());
            }
            if (progress) progress(i + 1, ids.size());
            continue;
        }
        const auto start = std::chrono::steady_clock::now();
        auto step = (*tracker)->track(frame->depth_mm, *neck, registered ? &frame->color : nullptr);
        if (!step) return make_error(at + ": " + step.error().reason);
        TorsoFrameResult r;
        r.ms = ms_since(start);
        r.frame = ids[i];
        r.camera_from_rest = step->camera_from_rest;
        r.lost = step->lost;
        r.inliers = step->inliers;
        r.steps = step->steps;
        r.rejected_steps = step->rejected_steps;
        eval.lost_frames += r.lost;
        ms.push_back(r.ms);
        if (!first_estimate) first_estimate = r.camera_from_rest;
        const glm::dmat4 estimated = r.camera_from_rest * glm::inverse(*first_estimate);
        r.rot_from_first_deg = rotation_angle_deg(estimated);
        spread.push_back(r.rot_from_first_deg);
        if (g.extra.contains("torso_pose") && g.extra["torso_pose"].contains("torso_to_camera")) {
            auto t = io::parse_rigid_rows(g.extra["torso_pose"]["torso_to_camera"], sequence_dir / io::kGroundTruthJson,
                                          "torso_pose.torso_to_camera");
            if (!t) return t.error();
            if (!first_truth) first_truth = *t;
            const glm::dmat4 true_motion = *t * glm::inverse(*first_truth);
            const glm::dvec4 p = *first_estimate * glm::dvec4(centroid_rest, 1.0);  // the centroid at frame s
            r.rot_err_deg = rotation_between_deg(estimated, true_motion);
            r.trans_err_mm = 1e3 * glm::distance(glm::dvec3(estimated * p), glm::dvec3(true_motion * p));
            rot_err.push_back(*r.rot_err_deg);
            trans_err.push_back(*r.trans_err_mm);
            eval.truth_rot_max_deg = std::max(eval.truth_rot_max_deg, rotation_angle_deg(true_motion));
        }
        eval.frames.push_back(r);
        last_pose = r.camera_from_rest;
        if (i + 1 == ids.size()) last_frame = std::move(*frame);
        if (progress) progress(i + 1, ids.size());
    }
    if ((*tracker)->building())
        return make_error(where + ": the torso proxy was not built: " + std::to_string(eval.calibration_frames) + " of " +
                          std::to_string(options.params.proxy.calibration_frames) + " calibration frames had a face");
    eval.tracked_frames = int(eval.frames.size());
    eval.has_truth = !rot_err.empty() && rot_err.size() == eval.frames.size();
    if (eval.has_truth) {
        eval.rot_median_deg = median(rot_err), eval.rot_max_deg = *std::max_element(rot_err.begin(), rot_err.end());
        eval.trans_median_mm = median(trans_err), eval.trans_max_mm = *std::max_element(trans_err.begin(), trans_err.end());
    }
    if (!spread.empty()) eval.spread_rot_median_deg = median(spread), eval.spread_rot_max_deg = *std::max_element(spread.begin(), spread.end());
    eval.ms_per_frame = mean(ms);
    if (!options.overlay.empty() && last_frame) {
        auto drawn = (*tracker)->draw_depth(last_pose);
        if (!drawn) return drawn.error();
        const bool on_color = last_frame->color.width == drawn->width && last_frame->color.height == drawn->height &&
                                color_k.fx == depth_k.fx && color_k.cx == depth_k.cx && color_k.cy == depth_k.cy;
        if (auto ok = write_torso_overlay(options.overlay, *last_frame, *drawn, on_color); !ok) return ok.error();
    }
    return eval;
}

}  // namespace headon::body
