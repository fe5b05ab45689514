#include "compute/reenact/pose_smoothing.h"

namespace headon::reenact {

namespace {

// Expressions of different lengths (one empty: the rest weights) are not blended.
std::vector<double> blend(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& c) {
    if (a.size() != b.size() || b.size() != c.size()) return b;
    std::vector<double> out(b.size());
    for (size_t i = 0; i < b.size(); ++i) out[i] = 0.25 * a[i] + 0.5 * b[i] + 0.25 * c[i];
    return out;
}

}  // namespace

vbr::FrameParams PoseSmoother::smoothed(const vbr::FrameParams& before, const vbr::FrameParams& at,
                                        const vbr::FrameParams& after) const {
    vbr::FrameParams out = at;
    for (size_t j = 0; j < out.pose.rotations.size(); ++j)
        out.pose.rotations[j] = 0.25 * before.pose.rotations[j] + 0.5 * at.pose.rotations[j] + 0.25 * after.pose.rotations[j];
    out.pose.root[3] = 0.25 * before.pose.root[3] + 0.5 * at.pose.root[3] + 0.25 * after.pose.root[3];
    out.pose.expression = blend(before.pose.expression, at.pose.expression, after.pose.expression);
    return out;
}

std::optional<vbr::FrameParams> PoseSmoother::push(const vbr::FrameParams& frame) {
    m_window.push_back(frame);
    if (m_window.size() == 1) return std::nullopt;
    // The window is f−1, f, f+1, or f, f+1 at the start (f standing in for its missing neighbour).
    vbr::FrameParams out = smoothed(m_window.front(), m_window[m_window.size() - 2], m_window.back());
    if (m_window.size() == 3) m_window.pop_front();
    return out;
}

std::optional<vbr::FrameParams> PoseSmoother::finish() {
    if (m_window.empty()) return std::nullopt;
    const vbr::FrameParams& at = m_window.back();
    vbr::FrameParams out = smoothed(m_window.front(), at, at);
    m_window.clear();
    return out;
}

}  // namespace headon::reenact
