#pragma once
// Pose-dependent frame retrieval (paper §5.2): per body part, the calibration frame whose part
// orientation (seen from the camera) is closest to the wanted one — the texture that needs the
// least warping. The choice is sticky: a part keeps its keyframe until another one is closer by
// more than `hysteresis_deg`, so that noise in the wanted pose (a tracker's jitter) does not make
// the texture flicker between neighbouring frames.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "compute/vbr/vbr_passes.h"

namespace headon::vbr {

struct RetrievalParams {
    // About the spacing of the keyframes of a 10 s calibration turn of 180° (1.8° at 10 fps) and
    // several times a tracker's frame-to-frame jitter (≲ 0.3°).
    double hysteresis_deg = 1.5;
};

using PartRotations = std::array<glm::dmat3, part_count>;  // part rest geometry → camera

class KeyframeRetrieval {
public:
    KeyframeRetrieval(std::vector<PartRotations> keyframes, RetrievalParams params);
    // The keyframe index per part for the wanted orientations; remembers the choice.
    std::array<size_t, part_count> choose(const PartRotations& wanted);
    void reset() { m_previous.reset(); }
    size_t keyframe_count() const { return m_keyframes.size(); }

private:
    std::vector<PartRotations> m_keyframes;
    RetrievalParams m_params;
    std::optional<std::array<size_t, part_count>> m_previous;
};

}  // namespace headon::vbr
