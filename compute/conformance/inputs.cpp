#include "compute/conformance/inputs.h"

#include <algorithm>
#include <cstdio>

#include "compute/common/synthetic_scene.h"
#include "engine/io/seven_scenes.h"

namespace headon::conformance {

namespace {

depth::ConformanceFrame synthetic_frame(const std::string& label, const glm::dmat4& pose) {
    Intrinsics k = synthetic::default_intrinsics();
    synthetic::RgbdImage image = synthetic::render_room(k, pose);
    return {label, std::move(image.depth_mm), std::move(image.color), k};
}

Result<depth::ConformanceFrame> real_frame(const io::SevenScenesSequence& sequence, int id) {
    auto frame = io::load_frame(sequence, id, true);
    if (!frame) return frame.error();
    char label[32];
    std::snprintf(label, sizeof(label), "7scenes.%06d", id);
    return depth::ConformanceFrame{label, std::move(frame->depth), std::move(frame->color), sequence.intrinsics};
}

}  // namespace

Result<Inputs> load_inputs(const std::filesystem::path& seven_scenes_dir) {
    auto sequence = io::open_seven_scenes(seven_scenes_dir);
    if (!sequence) return sequence.error();
    const auto& ids = sequence->frame_ids;
    auto target = real_frame(*sequence, ids.front());
    if (!target) return target.error();
    auto source = real_frame(*sequence, ids[std::min<size_t>(4, ids.size() - 1)]);
    if (!source) return source.error();

    // The target camera sits at the origin, so target_from_source is the source camera's pose.
    const glm::dmat4 moved = synthetic::rigid({0.01, -0.02, 0.005}, {0.03, -0.01, 0.02});
    const glm::dmat4 moved_far = synthetic::rigid({0.03, 0.05, -0.02}, {-0.02, 0.015, 0.01});
    Inputs inputs;
    inputs.synthetic = {"synthetic", synthetic_frame("synthetic.moved", moved), synthetic_frame("synthetic", glm::dmat4(1.0)),
                        glm::dmat4(1.0), moved};
    inputs.real = {"7scenes", std::move(*source), std::move(*target)};
    inputs.synthetic_large_motion = {"synthetic_large_motion", synthetic_frame("synthetic.moved_far", moved_far),
                                     inputs.synthetic.target, glm::dmat4(1.0), moved_far};
    return inputs;
}

}  // namespace headon::conformance
