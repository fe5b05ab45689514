#include "compute/facefit/frontal_frame.h"

#include <cmath>

#include "compute/facefit/landmark_lifting.h"

namespace headon::facefit {

Result<std::optional<FrontalFrame>> find_frontal_frame(const io::Sequence& sequence, const std::vector<size_t>& candidates,
                                                       landmarks::LandmarkDetector& detector,
                                                       const FrontalProgress& progress) {
    std::optional<FrontalFrame> frontal;
    for (size_t c = 0; c < candidates.size(); ++c) {
        auto frame = io::read_frame(sequence, candidates[c], {.color = true, .depth = false});
        if (!frame) return frame.error();
        const landmarks::GreyImage grey = landmarks::to_grey(frame->color);
        const std::vector<landmarks::FaceDetection> faces = detector.detect_faces(grey);
        if (progress) progress(c + 1, candidates.size(), candidates[c], faces.size());
        if (faces.empty()) continue;
        const landmarks::LandmarkPoints points = detector.fit(grey, faces.front().box);
        const double score = landmark_yaw_score(points);
        if (!frontal || std::abs(score) < std::abs(frontal->yaw_score)) frontal = FrontalFrame{candidates[c], points, score};
    }
    return frontal;
}

}  // namespace headon::facefit
