#pragma once
// The inputs every conformance run uses — `headon conformance` and tests/gpu alike: a synthetic
// room seen from poses with a known relative motion, and real 7-Scenes Kinect frames 0 and 4.
#include <filesystem>

#include "compute/icp/icp_conformance.h"
#include "engine/util/result.h"

namespace headon::conformance {

struct Inputs {
    icp::ConformancePair synthetic;  // target = the room from the origin, source = moved
    icp::ConformancePair real;       // target = frame 0, source = frame 4
    // The room from the origin and from a pose 3.5° and 2.7 cm away (the real pair moves 1.0° and
    // 2.3 mm): alignment checks whose tolerance is a small fraction of the motion. ICP checks only;
    // its target is `synthetic`'s, whose depth kernels are checked there.
    icp::ConformancePair synthetic_large_motion;
};

// seven_scenes_dir: a 7-Scenes folder (../shared/data/rgbd/7scenes_redkitchen). Errors name the file.
Result<Inputs> load_inputs(const std::filesystem::path& seven_scenes_dir);

}  // namespace headon::conformance
