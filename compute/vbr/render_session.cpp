#include "compute/vbr/render_session.h"

#include <fstream>

#include "compute/vbr/groundtruth_params.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::vbr {

int rig_gaze_class_count(const io::RigBundle& rig) {
    const nlohmann::json& stages = rig.info.value("stages", nlohmann::json::object());
    if (!stages.contains("eyes") || !stages["eyes"].contains("classes") || !stages["eyes"]["classes"].is_number_integer()) return 0;
    return stages["eyes"]["classes"].get<int>();
}

Result<std::vector<FrameParams>> rig_params_from_groundtruth(const io::RigBundle& rig, const io::Sequence& sequence,
                                                             std::vector<double>* head_residual_m) {
    const std::filesystem::path rig_json = rig.dir / "rig.json";
    if (!rig.info.contains("groundtruth_rest"))
        return make_error(quoted(rig_json) + " has no groundtruth_rest: the rig was not calibrated from synthetic input, "
                          "so ground-truth parameters cannot be related to it");
    const nlohmann::json& rest = rig.info["groundtruth_rest"];
    if (!rest.contains("torso_to_camera")) return make_error(quoted(rig_json) + ": groundtruth_rest has no torso_to_camera");
    auto head = io::parse_rigid_rows(rest.value("head_to_camera", nlohmann::json()), rig_json, "groundtruth_rest.head_to_camera");
    if (!head) return head.error();
    auto torso = io::parse_rigid_rows(rest["torso_to_camera"], rig_json, "groundtruth_rest.torso_to_camera");
    if (!torso) return torso.error();
    GroundTruthParamsOptions options;
    if (!rig.eyes_dir.empty()) {
        const nlohmann::json eyes = nlohmann::json::parse(std::ifstream(rig.eyes_dir / "eyes.json"), nullptr, false);
        if (eyes.is_object() && eyes.contains("classes") && eyes["classes"].is_array())
            for (const nlohmann::json& c : eyes["classes"])
                if (c.is_object() && !c.value("closed", true))
                    options.gaze_classes.push_back({c.value("id", 0), c.value("yaw_deg", 0.0), c.value("pitch_deg", 0.0)});
    }
    GroundTruthParamsReport report;
    auto params = params_from_groundtruth(sequence, rig.mesh.skeleton, *head, *torso, rig.mesh.morphs.target_count(), options, &report);
    if (params && head_residual_m) *head_residual_m = report.head_residual_m;
    return params;
}

}  // namespace headon::vbr
