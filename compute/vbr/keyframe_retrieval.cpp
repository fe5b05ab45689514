#include "compute/vbr/keyframe_retrieval.h"

#include <limits>

#include "engine/util/rotation.h"

namespace headon::vbr {

KeyframeRetrieval::KeyframeRetrieval(std::vector<PartRotations> keyframes, RetrievalParams params)
    : m_keyframes(std::move(keyframes)), m_params(params) {}

std::array<size_t, part_count> KeyframeRetrieval::choose(const PartRotations& wanted) {
    std::array<size_t, part_count> chosen{};
    for (uint32_t p = 0; p < part_count; ++p) {
        auto distance = [&](size_t k) { return rotation_angle_deg(glm::transpose(m_keyframes[k][p]) * wanted[p]); };
        double best = std::numeric_limits<double>::infinity();
        for (size_t k = 0; k < m_keyframes.size(); ++k)
            if (const double d = distance(k); d < best) best = d, chosen[p] = k;
        if (m_previous && distance((*m_previous)[p]) <= best + m_params.hysteresis_deg) chosen[p] = (*m_previous)[p];
    }
    m_previous = chosen;
    return chosen;
}

}  // namespace headon::vbr
