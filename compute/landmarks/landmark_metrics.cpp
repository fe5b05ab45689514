#include "compute/landmarks/landmark_metrics.h"

#include <string>

namespace headon::landmarks {

Result<double> mean_distance_px(const LandmarkPoints& predicted, const LandmarkPoints& truth,
                                const NmeOptions& options) {
    if (options.first < 0 || options.last >= kLandmarkCount || options.first > options.last)
        return make_error("NME: point range " + std::to_string(options.first) + "…" + std::to_string(options.last) +
                          " is empty or outside 0…67");
    if (!options.use.empty() && options.use.size() != size_t(kLandmarkCount))
        return make_error("NME: the mask has " + std::to_string(options.use.size()) + " entries, expected 68");
    double sum = 0;
    int count = 0;
    for (int i = options.first; i <= options.last; ++i) {
        if (!options.use.empty() && !options.use[size_t(i)]) continue;
        sum += glm::length(predicted[size_t(i)] - truth[size_t(i)]);
        ++count;
    }
    if (count == 0) return make_error("NME: the mask leaves no point to compare");
    return sum / count;
}

Result<double> nme(const LandmarkPoints& predicted, const LandmarkPoints& truth, const NmeOptions& options) {
    auto distance = mean_distance_px(predicted, truth, options);
    if (!distance) return distance;
    const double normaliser = glm::length(truth[kOuterEyeLeft] - truth[kOuterEyeRight]);
    if (!(normaliser >= 1.0)) return make_error("NME: the ground truth's outer eye corners are closer than 1 pixel");
    return *distance / normaliser;
}

}  // namespace headon::landmarks
