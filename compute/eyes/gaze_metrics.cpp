#include "compute/eyes/gaze_metrics.h"

#include <stdexcept>

#include "engine/util/rotation.h"

namespace headon::eyes {

GazeScore score_gaze(const std::vector<int>& labels, const std::vector<GazeTruth>& truth, int fixations) {
    if (labels.size() != truth.size()) throw std::invalid_argument("one truth per label is needed");
    GazeScore s;
    for (size_t i = 0; i < labels.size(); ++i) {
        const int label = labels[i];
        const GazeTruth& t = truth[i];
        if (label < 0) ++s.unlabelled;
        if (label == fixations) ++s.closed_found;
        if (t.closed) ++s.closed_truth;
        if (t.closed && label == fixations) ++s.closed_correct;
        if (!t.closed && !t.fixation) continue;  // a saccade: not scored
        ++s.scored;
        if (label < 0) ++s.unlabelled_scored;
        const int expected = t.closed ? fixations : *t.fixation;
        if (label == expected) ++s.correct;
    }
    return s;
}

PoseErrors pose_errors(const std::vector<glm::dmat4>& estimated, const std::vector<glm::dmat4>& truth,
                       const glm::dvec3& point) {
    if (estimated.size() != truth.size()) throw std::invalid_argument("one true pose per estimate is needed");
    PoseErrors e;
    for (size_t i = 0; i < estimated.size(); ++i) {
        e.rotation_deg.push_back(rotation_angle_deg(estimated[i] * glm::inverse(truth[i])));
        const glm::dvec3 a(estimated[i] * glm::dvec4(point, 1.0)), b(truth[i] * glm::dvec4(point, 1.0));
        e.translation_mm.push_back(1000.0 * glm::length(a - b));
    }
    return e;
}

}  // namespace headon::eyes
