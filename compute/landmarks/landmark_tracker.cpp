#include "compute/landmarks/landmark_tracker.h"

#include <algorithm>
#include <cmath>

namespace headon::landmarks {
namespace {

double box_size(const FaceBox& box) { return std::sqrt(std::max(box.area(), 0.0)); }

}  // namespace

const char* lost_reason_name(LostReason reason) {
    switch (reason) {
        case LostReason::none: return "none";
        case LostReason::jump: return "jump";
        case LostReason::rescale: return "rescale";
        case LostReason::collapse: return "collapse";
        case LostReason::outside: return "outside";
        case LostReason::check_elsewhere: return "check_elsewhere";
        case LostReason::unverified: return "unverified";
    }
    return "?";
}

namespace {

// Where the face is and how big, measured so that turning the head does not change it: the
// centroid of the inner points, and the nose-bridge-to-chin length (27 to 8), which yaw leaves
// alone. (The landmark box's width shrinks with yaw; framing by it feeds back — a box too wide
// for the face spreads the fit, whose wider box widens the next — and the track runs away.)
struct Anchor {
    glm::dvec2 center{0};
    double size = 1;
};
Anchor anchor_of(const LandmarkPoints& points) {
    Anchor a;
    for (int i = kFirstInnerLandmark; i < kLandmarkCount; ++i) a.center += points[size_t(i)];
    a.center /= double(kLandmarkCount - kFirstInnerLandmark);
    a.size = std::max(glm::length(points[8] - points[27]), 1.0);
    return a;
}

}  // namespace

LandmarkTracker::Framing LandmarkTracker::framing_of(const FaceBox& detection, const LandmarkPoints& points) {
    const Anchor a = anchor_of(points);
    return {(detection.center() - a.center) / a.size, glm::dvec2{detection.width(), detection.height()} / a.size};
}

FaceBox LandmarkTracker::frame_points(const LandmarkPoints& points) const {
    const Anchor a = anchor_of(points);
    const glm::dvec2 center = a.center + m_framing.center_offset * a.size;
    const glm::dvec2 half = 0.5 * m_framing.size_ratio * a.size;
    return {center.x - half.x, center.y - half.y, center.x + half.x, center.y + half.y};
}

LostReason LandmarkTracker::judge(const LandmarkPoints& previous, const LandmarkPoints& current, int width,
                                  int height) const {
    const FaceBox pb = bounding_box(previous), cb = bounding_box(current);
    const double previous_size = box_size(pb), current_size = box_size(cb);
    if (current_size <= 0 || previous_size <= 0) return LostReason::collapse;
    const double eye_spread = glm::length(current[kOuterEyeLeft] - current[kOuterEyeRight]);
    if (eye_spread < m_params.min_eye_spread * cb.width()) return LostReason::collapse;
    if (glm::length(cb.center() - pb.center()) > m_params.max_jump * previous_size) return LostReason::jump;
    const double step = current_size / previous_size;
    if (step > m_params.max_scale_step || step < 1.0 / m_params.max_scale_step) return LostReason::rescale;
    const FaceBox image{0, 0, double(width), double(height)};
    const FaceBox inside{std::max(cb.x0, image.x0), std::max(cb.y0, image.y0), std::min(cb.x1, image.x1),
                         std::min(cb.y1, image.y1)};
    if (inside.area() < m_params.min_inside * cb.area()) return LostReason::outside;
    return LostReason::none;
}

std::optional<TrackedFace> LandmarkTracker::start_from_search(const GreyImage& image,
                                                              const std::vector<FaceDetection>& faces) {
    if (faces.empty()) {
        ++m_stats.no_face;
        m_track.reset();
        return std::nullopt;
    }
    const FaceDetection& best = faces.front();
    TrackedFace face;
    face.points = m_detector.fit(image, best.box);
    face.source = FitSource::detected;
    face.box = best.box;
    face.detection_score = best.score;
    m_framing = framing_of(best.box, face.points);
    m_track = face;
    m_unverified = 0;
    return face;
}

std::optional<TrackedFace> LandmarkTracker::next(const GreyImage& image) {
    ++m_stats.frames;
    m_last_lost = LostReason::none;
    if (m_track) {
        TrackedFace face = *m_track;
        face.box = frame_points(m_track->points);
        face.points = m_detector.fit(image, face.box);
        face.source = FitSource::tracked;
        ++face.frames_since_detection;
        m_last_lost = judge(m_track->points, face.points, image.width, image.height);
        if (m_last_lost == LostReason::none) {
            const bool check = m_params.check_every > 0 && face.frames_since_detection >= m_params.check_every;
            if (!check) {
                ++m_stats.tracked;
                m_track = face;
                return face;
            }
            ++m_stats.searches;
            const std::vector<FaceDetection> faces = m_detector.detect_faces(image);
            if (faces.empty()) {  // a frontal search misses turned faces; the fit may still hold
                if (++m_unverified >= m_params.max_unverified_checks) {
                    m_last_lost = LostReason::unverified;
                    ++m_stats.lost[int(m_last_lost)];
                    ++m_stats.no_face;
                    m_track.reset();
                    return std::nullopt;  // this frame was searched: no face in it
                }
                ++m_stats.tracked;
                face.frames_since_detection = 0;  // searched: wait another period before the next check
                m_track = face;
                return face;
            }
            const FaceBox tracked = frame_points(face.points);
            for (const FaceDetection& d : faces)
                if (box_iou(d.box, tracked) >= m_params.min_check_iou) return start_from_search(image, {d});
            m_last_lost = LostReason::check_elsewhere;
            ++m_stats.lost[int(m_last_lost)];
            return start_from_search(image, faces);
        }
        ++m_stats.lost[int(m_last_lost)];
        m_track.reset();
    }
    ++m_stats.searches;
    return start_from_search(image, m_detector.detect_faces(image));
}

}  // namespace headon::landmarks
