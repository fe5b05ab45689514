#include "compute/body/skeleton_eval.h"

#include <fstream>

#include <nlohmann/json.hpp>

#include "engine/util/quoted.h"

namespace headon::body {

Result<io::Skeleton> load_true_skeleton(const io::Sequence& sequence, size_t proxy_frame) {
    const std::filesystem::path actor_path = sequence.dir / "groundtruth" / "actor.json";
    std::ifstream in(actor_path);
    if (!in) return make_error("ground truth: cannot read " + quoted(actor_path));
    const nlohmann::json actor = nlohmann::json::parse(in, nullptr, false);
    if (actor.is_discarded() || !actor.contains("skeleton") || !actor["skeleton"].is_object())
        return make_error("ground truth: " + quoted(actor_path) + " has no 'skeleton' object");
    if (proxy_frame >= sequence.frames.size()) return make_error("ground truth: the proxy frame is outside the sequence");
    const io::FrameGroundTruth& frame = io::frame_groundtruth(sequence, proxy_frame);
    if (!frame.head_pose || !frame.head_pose->head_to_camera)
        return make_error("ground truth: frame " + std::to_string(proxy_frame) + " has no head_pose.head_to_camera");
    io::Skeleton truth;
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        const nlohmann::json& p = actor["skeleton"].value(io::joint_names[j], nlohmann::json());
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
            return make_error("ground truth: " + quoted(actor_path) + " 'skeleton' has no 3-vector '" +
                              io::joint_names[j] + "'");
        const glm::dvec4 head_frame(p[0].get<double>(), p[1].get<double>(), p[2].get<double>(), 1.0);
        truth.rest_positions[j] = glm::dvec3(*frame.head_pose->head_to_camera * head_frame);
    }
    return truth;
}

JointErrors joint_errors(const io::Skeleton& placed, const io::Skeleton& truth) {
    JointErrors e;
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        e.per_joint_mm[j] = 1000.0 * glm::length(placed.rest_positions[j] - truth.rest_positions[j]);
        e.mean_mm += e.per_joint_mm[j] / double(io::joint_count);
    }
    return e;
}

}  // namespace headon::body
