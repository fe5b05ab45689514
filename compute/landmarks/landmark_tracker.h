#pragma once
// Detect once, then follow: a HOG search of a 640×480 frame costs about six tracked fits here
// (40–64 ms against 9–11 ms, docs/accuracy.md), so LandmarkTracker searches only when it has no
// face, and otherwise fits this frame's points in the box that the previous frame's points give.
//
// The box. A detector frames faces in its own way (dlib's HOG box is a square over brows, eyes,
// nose and mouth, narrower than the jaw), and its landmark model expects that framing. So when a
// detection starts a track, the tracker records where the detection box lies relative to the
// fitted landmarks — the offset of its centre from the inner points' centroid and its width and
// height, in units of the nose-bridge-to-chin length (points 27–8), which head yaw leaves
// unchanged — and each later frame frames the face by applying that relation to the previous
// frame's points. (Framing by the landmarks' bounding box instead ran away on turning heads: the
// box's width follows yaw.)
//
// The fit is lost (and the same frame is searched again) when any of these hold — all measurable
// per frame, no detector-specific score needed (the first that holds is reported):
//   collapse:  the outer-eye-corner distance fell below `min_eye_spread` × the landmark box's
//              width (default 0.2; dlib's fits measured 0.44–0.60 on the studio's −60…+60°
//              turn), i.e. the shape has degenerated;
//   jump:      the landmark box's centre moved by more than `max_jump` × its previous size
//              (default 0.35: faces at 30 fps move a few percent of their size per frame);
//   rescale:   the landmark box's size changed by more than a factor `max_scale_step`
//              (default 1.3);
//   outside:   less than `min_inside` (default 0.5) of the landmark box lies in the image.
// And every `check_every` tracked frames (default 10, a third of a second at 30 fps) the image is
// searched anyway: a detection overlapping the track (IoU ≥ `min_check_iou`, default 0.3) restarts
// the track from it (so drift cannot accumulate); a detection elsewhere with none on the track
// means the track has wandered, and the detection replaces it (check_elsewhere); no detection keeps
// the track, since a frontal detector misses faces turned further than the fit still follows — but
// after `max_unverified_checks` (default 2) such searches in a row the track is given up
// (unverified). That last rule is what ends a track on a face turning to profile: dlib's fit keeps
// a frontal-looking shape there, which no shape rule can tell from a good fit, and slides off the
// face (measured on the studio's 180° turn, docs/accuracy.md).
#include <optional>

#include "compute/landmarks/landmark_detector.h"

namespace headon::landmarks {

struct TrackerParams {
    double max_jump = 0.35;
    double max_scale_step = 1.3;
    double min_eye_spread = 0.2;
    double min_inside = 0.5;
    int check_every = 10;  // 0: never search while tracking
    double min_check_iou = 0.3;
    int max_unverified_checks = 2;
};

enum class FitSource : uint8_t {
    detected,  // the points were fitted in a box the search found this frame
    tracked,   // fitted in the box that followed from the previous frame
};

enum class LostReason : uint8_t { none, jump, rescale, collapse, outside, check_elsewhere, unverified };
const char* lost_reason_name(LostReason reason);

struct TrackedFace {
    LandmarkPoints points{};
    FitSource source = FitSource::detected;
    FaceBox box;                  // the box the points were fitted in
    double detection_score = 0;   // the search's score when detected; the last detection's when tracked
    int frames_since_detection = 0;
};

struct TrackerStats {
    int frames = 0, searches = 0, tracked = 0, no_face = 0;
    int lost[7] = {};  // by LostReason
};

class LandmarkTracker {
public:
    LandmarkTracker(LandmarkDetector& detector, TrackerParams params = {}) : m_detector(detector), m_params(params) {}

    // This frame's face, or nullopt when the search finds none.
    std::optional<TrackedFace> next(const GreyImage& image);
    // Forgets the track (the next frame is searched), e.g. at a cut.
    void reset() { m_track.reset(); }
    const TrackerStats& stats() const { return m_stats; }
    // Why the last lost fit was given up (none if the last frame kept its track).
    LostReason last_lost() const { return m_last_lost; }

    // The loss test on its own (tests, diagnostics): the rule above for points fitted in a frame of
    // `width` × `height` after `previous`.
    LostReason judge(const LandmarkPoints& previous, const LandmarkPoints& current, int width, int height) const;

private:
    struct Framing {  // detection box relative to the points' centroid, in units of their 27–8 length
        glm::dvec2 center_offset{0}, size_ratio{1};
    };
    static Framing framing_of(const FaceBox& detection, const LandmarkPoints& points);
    FaceBox frame_points(const LandmarkPoints& points) const;
    std::optional<TrackedFace> start_from_search(const GreyImage& image, const std::vector<FaceDetection>& faces);

    LandmarkDetector& m_detector;
    TrackerParams m_params;
    std::optional<TrackedFace> m_track;
    Framing m_framing;
    TrackerStats m_stats;
    LostReason m_last_lost = LostReason::none;
    int m_unverified = 0;  // searches in a row, while tracking, that found no face
};

}  // namespace headon::landmarks
