#pragma once
// Gaze classes of an eye-calibration recording from the images alone (paper §4.1, eye part): the
// protocol shows K fixation targets in a known order, but a real user's timing is not exact, so
// the classes are found in the per-frame appearance of the eye crop, not read off a timeline.
//
// Input: one appearance vector per frame (the head-aligned eye crop, eye_crop.h), all the same
// length. Two steps:
//  1. Blinks. A blink is short (≈ 0.26 s) against a fixation (≈ 0.67 s in the 20-s protocol), so
//     the per-pixel median over a window of ±`median_window_s` around a frame is the open eye of
//     the fixation it belongs to even while the lid moves. The frame that departs most from its
//     window median is taken as a closed candidate when that departure is far above the typical
//     one (no blink otherwise); the closed appearance C is the median of all frames that project
//     beyond 3/4 of the way onto that candidate's departure. Each frame's closure is then the
//     projection t = ⟨x − m, C − m⟩ / |C − m|² of its departure onto C's (0 open … 1 closed); the
//     lid covers the eye progressively, so t follows the fraction covered, and "closed" means
//     t > 0.5, the studio's "more than half closed".
//  2. Fixations. The open frames (t ≤ `open_closure`) are split into exactly K segments, in time
//     order, by the least-squares piecewise-constant fit (dynamic programming over all split
//     points: the K−1 splits that minimise the summed squared departure of each frame from its
//     segment's mean). Segment k is target k. No threshold decides where a saccade is: the fit
//     puts the K−1 splits at the K−1 largest appearance changes that keep segments in order.
//     Frames the lid was moving in (and their neighbours) keep the segment their time falls in; a
//     run of them at a split is shared half and half between the two segments.
// A frame next to a split whose appearance has gone more than `transition_fraction` of the way
// from its segment's mean toward the neighbouring segment's is a "transition" (mid-saccade): it
// gets no class.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace headon::eyes {

inline constexpr int k_transition = -1;

struct GazeSegmentationParams {
    int fixations = 15;              // K: the protocol's targets (a 5 × 3 grid)
    double median_window_s = 0.3;    // half-width of the temporal median (longer than a blink's half)
    double closed_closure = 0.5;     // t above: closed (the studio's "more than half closed")
    double open_closure = 0.1;       // t above: the lid is moving; the frame does not shape the fixation fit
    int blink_margin_frames = 1;     // … nor do its neighbours this many frames either side
    double transition_fraction = 0.25;
    // A departure this many times the median departure marks a real blink; below it the sequence is
    // taken to have none (then no frame is closed).
    double blink_departure_ratio = 10.0;
};

struct GazeSegmentation {
    // Per frame: 0..K−1 a fixation target, K the closed class, k_transition none.
    std::vector<int> labels;
    std::vector<double> closure;       // t per frame
    std::vector<int> segment;          // the fixation segment each frame's time falls in, 0..K−1
    std::vector<bool> lid_still;       // the frame shaped the fixation fit (no lid motion at or next to it)
    std::vector<size_t> segment_start; // first frame of each segment (K entries)
    bool blinks_found = false;
};

// `frames[i]` is frame i's appearance; `fps` converts the median window to frames. Errors are
// programming errors (empty input, vectors of different lengths, fewer open frames than K):
// they throw std::invalid_argument with the reason.
GazeSegmentation segment_gaze(const std::vector<std::vector<float>>& frames, double fps,
                              const GazeSegmentationParams& params = {});

// The least-squares piecewise-constant split of weighted frames into `segments` segments (step 2
// above, exposed for tests): returns the first frame of each segment. A frame of weight 0 adds
// nothing to any cost; every segment holds at least one frame of positive weight.
std::vector<size_t> piecewise_constant_splits(const std::vector<std::vector<float>>& frames,
                                              const std::vector<float>& weights, int segments);

}  // namespace headon::eyes
