#include "compute/vbr/groundtruth_params.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::vbr {

namespace {

using nlohmann::json;

struct FrameWhere {
    const io::Sequence& seq;
    size_t frame = 0;
    Error error(const std::string& what) const {
        return make_error("sequence " + quoted(seq.dir) + ": frame " + std::to_string(frame) + ": " + what);
    }
};

Result<glm::dmat4> head_to_camera(const FrameWhere& where, const io::FrameGroundTruth& gt) {
    if (!gt.head_pose || !gt.head_pose->head_to_camera) return where.error("the ground truth has no 'head_pose.head_to_camera'");
    if (gt.head_pose->camera != "depth")
        return where.error("'head_pose' is in the " + gt.head_pose->camera + " camera, the rig's rest in the depth camera");
    return *gt.head_pose->head_to_camera;
}

Result<glm::dmat4> torso_to_camera(const FrameWhere& where, const io::FrameGroundTruth& gt) {
    const auto pose = gt.extra.find("torso_pose");
    if (pose == gt.extra.end() || !pose->is_object() || !pose->contains("torso_to_camera"))
        return where.error("the ground truth has no 'torso_pose.torso_to_camera'");
    if (const auto camera = pose->find("camera"); camera != pose->end() && *camera != "depth")
        return where.error("'torso_pose' is not in the depth camera (" + camera->dump() + "), the rig's rest is");
    return io::parse_rigid_rows((*pose)["torso_to_camera"], where.seq.dir / where.seq.groundtruth_file,
                                "frames[" + std::to_string(where.frame) + "].torso_pose.torso_to_camera");
}

Result<std::vector<double>> expression(const FrameWhere& where, const io::FrameGroundTruth& gt, size_t count) {
    const auto e = gt.extra.find("expression");
    if (e == gt.extra.end() || !e->is_array()) return where.error("the ground truth has no 'expression' array");
    if (e->size() != count)
        return where.error("'expression' has " + std::to_string(e->size()) + " weights, the rig " + std::to_string(count));
    std::vector<double> weights;
    for (const json& w : *e) {
        const double x = w.is_number() ? w.get<double>() : std::numeric_limits<double>::quiet_NaN();
        if (!std::isfinite(x) || x < -1e-6 || x > 1.0 + 1e-6)
            return where.error("'expression' holds " + w.dump() + ", not a weight in [0, 1]");
        weights.push_back(std::clamp(x, 0.0, 1.0));
    }
    return weights;
}

Result<void> gaze(const FrameWhere& where, const io::FrameGroundTruth& gt, const std::vector<GazeDirection>& classes,
                  FrameParams& out) {
    const auto g = gt.extra.find("gaze");
    if (g == gt.extra.end()) return {};
    if (!g->is_object()) return where.error("'gaze' is not an object");
    if (const auto closed = g->find("closed"); closed != g->end()) {
        if (!closed->is_boolean()) return where.error("'gaze.closed' is not true or false");
        if (closed->get<bool>()) {  // a blink during a fixation keeps its class in the truth; closed wins
            out.eyes_closed = true;
            return {};
        }
    }
    if (const auto c = g->find("class"); c != g->end()) {
        if (!c->is_number_integer() || c->get<int64_t>() < 0) return where.error("'gaze.class' is not a class number");
        out.gaze_class = int(c->get<int64_t>());
        return {};
    }
    const auto yaw = g->find("yaw_deg"), pitch = g->find("pitch_deg");
    if (classes.empty() || yaw == g->end() || pitch == g->end()) return {};
    if (!yaw->is_number() || !pitch->is_number()) return where.error("'gaze.yaw_deg' or 'gaze.pitch_deg' is not a number");
    out.gaze_class = nearest_gaze_class(classes, yaw->get<double>(), pitch->get<double>());
    return {};
}

}  // namespace

int nearest_gaze_class(const std::vector<GazeDirection>& classes, double yaw_deg, double pitch_deg) {
    double best = std::numeric_limits<double>::infinity();
    int id = -1;
    for (const GazeDirection& c : classes) {
        // Distance in the (yaw, pitch) plane: the classes are a grid in these angles (eyes.json).
        const double d = std::hypot(yaw_deg - c.yaw_deg, pitch_deg - c.pitch_deg);
        if (d < best) best = d, id = c.class_id;
    }
    return id;
}

Result<std::vector<FrameParams>> params_from_groundtruth(const io::Sequence& seq, const io::Skeleton& skeleton,
                                                         const glm::dmat4& rest_head_to_camera,
                                                         const glm::dmat4& rest_torso_to_camera, size_t expression_count,
                                                         const GroundTruthParamsOptions& options,
                                                         GroundTruthParamsReport* report) {
    if (seq.groundtruth.size() != seq.frames.size() || seq.frames.empty())
        return make_error("sequence " + quoted(seq.dir) + " has no ground truth (groundtruth/groundtruth.json) to render from");
    const glm::dmat4 head_rest_inverse = glm::inverse(rest_head_to_camera);
    const glm::dmat4 torso_rest_inverse = glm::inverse(rest_torso_to_camera);
    std::vector<FrameParams> frames;
    frames.reserve(seq.frames.size());
    if (report) report->head_residual_m.clear();
    for (size_t i = 0; i < seq.frames.size(); ++i) {
        const FrameWhere where{seq, i};
        const io::FrameGroundTruth& gt = seq.groundtruth[i];
        auto head = head_to_camera(where, gt);
        if (!head) return head.error();
        auto torso = torso_to_camera(where, gt);
        if (!torso) return torso.error();
        auto weights = expression(where, gt, expression_count);
        if (!weights) return weights.error();
        FrameParams p;
        p.frame = i;
        p.timestamp_us = seq.frames[i].timestamp_us;
        if (auto g = gaze(where, gt, options.gaze_classes, p); !g) return g.error();
        const body::PoseFit fit = body::fit_pose(skeleton, *torso * torso_rest_inverse, *head * head_rest_inverse, options.pose_fit);
        p.pose = fit.pose;
        p.pose.expression = std::move(*weights);
        if (report) report->head_residual_m.push_back(fit.head_residual_m);
        frames.push_back(std::move(p));
    }
    return frames;
}

}  // namespace headon::vbr
