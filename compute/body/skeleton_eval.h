#pragma once
// The placed skeleton against the synthetic studio's (issue 9 item 10, `joint_error_mm`): the
// studio states its joints in the head frame at rest (groundtruth/actor.json "skeleton"); the
// proxy lives in the camera of the first fused frame, so that frame's head_to_camera takes them
// into proxy space.
#include <array>

#include "engine/io/rig_types.h"
#include "engine/io/sequence.h"
#include "engine/util/result.h"

namespace headon::body {

// Errors name the file and the field: no actor.json, no skeleton or joint, no head pose.
Result<io::Skeleton> load_true_skeleton(const io::Sequence& sequence, size_t proxy_frame);

struct JointErrors {
    std::array<double, io::joint_count> per_joint_mm{};  // torso, neck, head
    double mean_mm = 0;
};
JointErrors joint_errors(const io::Skeleton& placed, const io::Skeleton& truth);

}  // namespace headon::body
