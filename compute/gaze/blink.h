#pragma once
// Blinks from the lid opening (gaze_geometry.h lid_opening): closure = 1 − opening / open, clamped
// to [0, 1], where "open" is this person's open eye — the 90th percentile of the opening over the
// last `open_window` frames (a blink lasts ~8 frames at 30 fps, so it never reaches that percentile),
// or the prior until 10 frames are seen. The eyes are closed when the two closures' mean exceeds
// `closed_threshold` (the studio's truth: both eyes more than half closed; one eye's landmarks may
// be the noisier, so the decision pools them).
#include <array>
#include <deque>
#include <vector>

#include "compute/gaze/gaze_params.h"

namespace headon::gaze {

struct BlinkState {
    std::array<double, 2> closure{0, 0};
    bool closed = false;
};

class BlinkDetector {
public:
    explicit BlinkDetector(const GazeParams& params) : m_params(params) {}
    BlinkState update(const std::array<double, 2>& opening);
    void reset() { m_history[0].clear(), m_history[1].clear(); }
    double open_reference(int eye) const;

private:
    GazeParams m_params;
    std::array<std::deque<double>, 2> m_history;
};

// F1 of `found` against `truth` (per frame); 1 when neither has a positive (nothing to find, none found).
struct BinaryScore {
    int true_positive = 0, false_positive = 0, false_negative = 0;
    double f1() const;
};
BinaryScore score_binary(const std::vector<bool>& found, const std::vector<bool>& truth);

}  // namespace headon::gaze
