#pragma once
// Optional temporal smoothing of the transferred parameters (issue 12 item 1) at one frame of
// latency: frame f goes out when f + 1 has arrived, as ¼ p(f−1) + ½ p(f) + ¼ p(f+1) of its
// expression weights, joint rotations (axis-angle; neighbouring frames differ by a few degrees, where
// averaging the vectors and the rotations agree to second order) and root translation. The gaze
// class and the closed eyes are frame f's own: a class is not a quantity to average, and a blink
// must not be smeared away. The first and the last frame repeat themselves as their missing
// neighbour.
#include <deque>
#include <optional>

#include "compute/vbr/render_params.h"

namespace headon::reenact {

class PoseSmoother {
public:
    // The frame that can go out now (none for the first frame).
    std::optional<vbr::FrameParams> push(const vbr::FrameParams& frame);
    // The last frame, once the input has ended (none if nothing is pending).
    std::optional<vbr::FrameParams> finish();

private:
    vbr::FrameParams smoothed(const vbr::FrameParams& before, const vbr::FrameParams& at, const vbr::FrameParams& after) const;
    std::deque<vbr::FrameParams> m_window;  // at most f−1, f
};

}  // namespace headon::reenact
