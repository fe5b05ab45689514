#pragma once
// Blinks from two cues per eye, the larger winning:
//   lids:      closure = 1 − opening / open (gaze_geometry.h lid_opening), where "open" is this
//              person's open eye — the 90th percentile of the opening over the last `open_window`
//              frames (a blink lasts ~8 frames at 30 fps, so it never reaches that percentile), or
//              the prior until 10 frames are seen;
//   darkness:  the found iris disc's mean luma over the skin around the eye (eye_darkness.h): an
//              open eye shows a dark iris there, a closed one the lid's skin, so closure = (d − d_open) /
//              (1 − d_open) with d_open the window's 10th percentile. This is the cue that still works
//              when a landmark fit keeps the lids apart over a closed eye (dlib's does: on the studio's
//              blinks its lid distance barely drops, docs/accuracy.md).
// Both clamped to [0, 1]. The eyes are closed when the two eyes' closures' mean exceeds
// `closed_threshold` (the studio's truth: both eyes more than half closed; one eye's landmarks may
// be the noisier, so the decision pools them).
#include <array>
#include <cmath>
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
    // `darkness`: NaN where it could not be measured (the lids closed to less than a few pixels).
    BlinkState update(const std::array<double, 2>& opening, const std::array<double, 2>& darkness = {NAN, NAN});
    void reset() {
        for (auto& h : m_history) h.clear();
        for (auto& h : m_darkness) h.clear();
    }
    double open_reference(int eye) const;
    double open_darkness(int eye) const;

private:
    GazeParams m_params;
    std::array<std::deque<double>, 2> m_history, m_darkness;
};

// F1 of `found` against `truth` (per frame); 1 when neither has a positive (nothing to find, none found).
struct BinaryScore {
    int true_positive = 0, false_positive = 0, false_negative = 0;
    double f1() const;
};
BinaryScore score_binary(const std::vector<bool>& found, const std::vector<bool>& truth);

}  // namespace headon::gaze
