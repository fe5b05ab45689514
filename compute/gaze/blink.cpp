#include "compute/gaze/blink.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace headon::gaze {

double BlinkDetector::open_reference(int eye) const {
    const std::deque<double>& h = m_history[eye];
    if (h.size() < 10) return m_params.open_ratio_prior;
    std::vector<double> sorted(h.begin(), h.end());
    const size_t k = size_t(0.9 * double(sorted.size() - 1) + 0.5);
    std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
    return sorted[k];
}

double BlinkDetector::open_darkness(int eye) const {
    const std::deque<double>& h = m_darkness[eye];
    if (h.size() < 10) return m_params.open_darkness_prior;
    std::vector<double> sorted(h.begin(), h.end());
    const size_t k = size_t(0.1 * double(sorted.size() - 1) + 0.5);
    std::nth_element(sorted.begin(), sorted.begin() + ptrdiff_t(k), sorted.end());
    return sorted[k];
}

BlinkState BlinkDetector::update(const std::array<double, 2>& opening, const std::array<double, 2>& darkness) {
    BlinkState out;
    const size_t window = size_t(std::max(m_params.open_window, 1));
    for (int e = 0; e < 2; ++e) {
        m_history[e].push_back(opening[e]);
        while (m_history[e].size() > window) m_history[e].pop_front();
        const double open = open_reference(e);
        out.closure[e] = open > 0 ? std::clamp(1.0 - opening[e] / open, 0.0, 1.0) : 0.0;
        if (std::isfinite(darkness[e])) {
            m_darkness[e].push_back(darkness[e]);
            while (m_darkness[e].size() > window) m_darkness[e].pop_front();
            const double d_open = open_darkness(e);
            if (d_open < 1.0) out.closure[e] = std::max(out.closure[e], std::clamp((darkness[e] - d_open) / (1.0 - d_open), 0.0, 1.0));
        }
    }
    out.closed = 0.5 * (out.closure[0] + out.closure[1]) > m_params.closed_threshold;
    return out;
}

double BinaryScore::f1() const {
    const int denominator = 2 * true_positive + false_positive + false_negative;
    return denominator ? 2.0 * true_positive / double(denominator) : 1.0;
}

BinaryScore score_binary(const std::vector<bool>& found, const std::vector<bool>& truth) {
    if (found.size() != truth.size()) throw std::invalid_argument("score_binary: sizes differ");
    BinaryScore s;
    for (size_t i = 0; i < found.size(); ++i) {
        if (found[i] && truth[i]) ++s.true_positive;
        else if (found[i]) ++s.false_positive;
        else if (truth[i]) ++s.false_negative;
    }
    return s;
}

}  // namespace headon::gaze
