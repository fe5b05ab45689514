// LandmarkTracker (compute/landmarks/landmark_tracker.h) with a scripted detector: it searches once
// and then follows, keeps the detector's framing, and re-searches exactly when the documented
// rule says the fit is lost.
#include <gtest/gtest.h>

#include <cmath>

#include "compute/landmarks/landmark_tracker.h"

using namespace headon::landmarks;

namespace {

// A stand-in for a real detector. The "world" is one face (centre, size) that the test moves;
// the search finds it (its box sits a little above the landmarks' centre and is 0.9 of their
// size, as a real detector frames faces its own way); a fit in a box near the face converges on
// the face, a fit elsewhere returns the template in the box (what a cascade does on no face).
// `distortion` corrupts the next fits to trigger each loss rule.
class ScriptedDetector final : public LandmarkDetector {
public:
    glm::dvec2 face_center{320, 240};
    double face_size = 160;
    bool face_visible = true;
    bool search_blind = false;  // the search misses the face, the fit still sees it
    enum class Distortion { none, collapse, shift, grow } distortion = Distortion::none;
    int searches = 0, fits = 0;
    FaceBox last_fit_box;

    std::string name() const override { return "scripted"; }

    std::vector<FaceDetection> detect_faces(const GreyImage&) override {
        ++searches;
        if (!face_visible || search_blind) return {};
        const glm::dvec2 c = face_center + glm::dvec2(0, -0.1 * face_size);
        const double h = 0.45 * face_size;
        return {{{c.x - h, c.y - h, c.x + h, c.y + h}, 1.5}};
    }

    LandmarkPoints fit(const GreyImage&, const FaceBox& box) override {
        ++fits;
        last_fit_box = box;
        const double box_size = std::sqrt(box.area());
        const bool converges = face_visible && glm::length(box.center() - face_center) < 0.5 * face_size;
        // Off the face, the template sits where this detector's framing puts a face in `box`.
        LandmarkPoints p = converges ? place(face_center, face_size)
                                     : place(box.center() + glm::dvec2(0, 0.1 * box_size / 0.9), box_size / 0.9);
        if (distortion == Distortion::collapse) p[kOuterEyeLeft] = p[kOuterEyeRight] + glm::dvec2(1, 0);
        if (distortion == Distortion::shift)
            for (auto& q : p) q += glm::dvec2(0.5 * face_size, 0);
        if (distortion == Distortion::grow)
            for (auto& q : p) q = face_center + 1.5 * (q - face_center);
        return p;
    }

    // A face-like template: points on an ellipse spanning exactly [-0.5, 0.5]² × size, eye corners
    // 0.6 × size apart.
    static LandmarkPoints place(glm::dvec2 center, double size) {
        LandmarkPoints p{};
        for (int i = 0; i < kLandmarkCount; ++i) {
            const double a = 2 * M_PI * i / kLandmarkCount;
            p[size_t(i)] = center + 0.5 * size * glm::dvec2(std::cos(a), std::sin(a));
        }
        p[kOuterEyeRight] = center + size * glm::dvec2(-0.3, -0.1);
        p[kOuterEyeLeft] = center + size * glm::dvec2(0.3, -0.1);
        return p;
    }
};

const GreyImage kImage(640, 480);

}  // namespace

TEST(LandmarkTracker, SearchesOnceThenFollowsAMovingFace) {
    ScriptedDetector detector;
    LandmarkTracker tracker(detector, {.check_every = 0});
    for (int frame = 0; frame < 20; ++frame) {
        detector.face_center = {300.0 + 4 * frame, 240.0 - 2 * frame};  // 2.7 % of the size per frame
        auto face = tracker.next(kImage);
        ASSERT_TRUE(face.has_value()) << frame;
        EXPECT_EQ(face->source, frame == 0 ? FitSource::detected : FitSource::tracked) << frame;
        EXPECT_NEAR(face->points[kOuterEyeLeft].x, detector.face_center.x + 0.3 * 160, 1e-9) << frame;
    }
    EXPECT_EQ(detector.searches, 1);
    EXPECT_EQ(tracker.stats().searches, 1);
    EXPECT_EQ(tracker.stats().tracked, 19);
}

TEST(LandmarkTracker, TheTrackedBoxKeepsTheDetectorsFraming) {
    ScriptedDetector detector;
    LandmarkTracker tracker(detector, {.check_every = 0});
    const FaceBox detected = detector.detect_faces(kImage).front().box;
    ASSERT_TRUE(tracker.next(kImage));
    ASSERT_TRUE(tracker.next(kImage));  // the face has not moved: the same box as the search's
    EXPECT_NEAR(detector.last_fit_box.x0, detected.x0, 1e-9);
    EXPECT_NEAR(detector.last_fit_box.y0, detected.y0, 1e-9);
    EXPECT_NEAR(detector.last_fit_box.x1, detected.x1, 1e-9);
    EXPECT_NEAR(detector.last_fit_box.y1, detected.y1, 1e-9);
}

TEST(LandmarkTracker, EachLossRuleTriggersASearchInTheSameFrame) {
    struct Case {
        ScriptedDetector::Distortion distortion;
        LostReason reason;
    };
    for (const Case c : {Case{ScriptedDetector::Distortion::collapse, LostReason::collapse},
                         Case{ScriptedDetector::Distortion::shift, LostReason::jump},
                         Case{ScriptedDetector::Distortion::grow, LostReason::rescale}}) {
        ScriptedDetector detector;
        LandmarkTracker tracker(detector, {.check_every = 0});
        ASSERT_TRUE(tracker.next(kImage));
        ASSERT_TRUE(tracker.next(kImage));
        EXPECT_EQ(tracker.last_lost(), LostReason::none);
        detector.distortion = c.distortion;
        auto face = tracker.next(kImage);
        EXPECT_EQ(tracker.last_lost(), c.reason) << lost_reason_name(c.reason);
        EXPECT_EQ(detector.searches, 2) << lost_reason_name(c.reason);
        ASSERT_TRUE(face.has_value());
        EXPECT_EQ(face->source, FitSource::detected);
        EXPECT_EQ(tracker.stats().lost[int(c.reason)], 1);
    }
}

TEST(LandmarkTracker, AFaceLeavingTheImageIsLost) {
    ScriptedDetector detector;
    LandmarkTracker tracker(detector, {.check_every = 0});
    detector.face_center = {600, 240};
    ASSERT_TRUE(tracker.next(kImage));
    detector.face_center = {640, 240};  // moves 40 px (a quarter of its size) to the border
    auto face = tracker.next(kImage);
    EXPECT_EQ(tracker.last_lost(), LostReason::none) << "half inside still tracks";
    detector.face_center = {680, 240};  // now less than half of the landmark box is inside
    face = tracker.next(kImage);
    EXPECT_EQ(tracker.last_lost(), LostReason::outside);
}

TEST(LandmarkTracker, TheRuleItselfOnHandMadeShapes) {
    ScriptedDetector detector;
    LandmarkTracker tracker(detector);
    const LandmarkPoints a = ScriptedDetector::place({320, 240}, 100);
    EXPECT_EQ(tracker.judge(a, ScriptedDetector::place({354, 240}, 100), 640, 480), LostReason::none);
    EXPECT_EQ(tracker.judge(a, ScriptedDetector::place({356, 240}, 100), 640, 480), LostReason::jump);
    EXPECT_EQ(tracker.judge(a, ScriptedDetector::place({320, 240}, 129), 640, 480), LostReason::none);
    EXPECT_EQ(tracker.judge(a, ScriptedDetector::place({320, 240}, 131), 640, 480), LostReason::rescale);
    EXPECT_EQ(tracker.judge(a, ScriptedDetector::place({320, 240}, 76), 640, 480), LostReason::rescale);
    LandmarkPoints narrow = a;
    narrow[kOuterEyeLeft] = narrow[kOuterEyeRight] + glm::dvec2(19, 0);  // 0.19 of the 100 px width
    EXPECT_EQ(tracker.judge(a, narrow, 640, 480), LostReason::collapse);
    narrow[kOuterEyeLeft] = narrow[kOuterEyeRight] + glm::dvec2(21, 0);
    EXPECT_EQ(tracker.judge(a, narrow, 640, 480), LostReason::none);
}

TEST(LandmarkTracker, NoFaceMeansNoResultAndASearchNextFrame) {
    ScriptedDetector detector;
    detector.face_visible = false;
    LandmarkTracker tracker(detector);
    EXPECT_FALSE(tracker.next(kImage).has_value());
    EXPECT_FALSE(tracker.next(kImage).has_value());
    EXPECT_EQ(detector.searches, 2);
    EXPECT_EQ(tracker.stats().no_face, 2);
    detector.face_visible = true;
    auto face = tracker.next(kImage);
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(face->source, FitSource::detected);
}

TEST(LandmarkTracker, ThePeriodicSearchReanchorsOrReplacesAWanderedTrack) {
    ScriptedDetector detector;
    LandmarkTracker tracker(detector, {.check_every = 5});
    for (int frame = 0; frame < 5; ++frame) ASSERT_TRUE(tracker.next(kImage));
    EXPECT_EQ(detector.searches, 1);
    auto face = tracker.next(kImage);  // the 5th tracked frame: a search, overlapping the track
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(detector.searches, 2);
    EXPECT_EQ(face->source, FitSource::detected);
    EXPECT_EQ(tracker.last_lost(), LostReason::none);

    // The face teleports; a fit far from it returns the template in the stale box (no jump seen),
    // so only the periodic search can notice.
    detector.face_center = {120, 120};
    for (int frame = 0; frame < 4; ++frame) {
        face = tracker.next(kImage);
        ASSERT_TRUE(face.has_value());
        EXPECT_EQ(face->source, FitSource::tracked);
        EXPECT_GT(face->points[kOuterEyeLeft].x, 300) << "the track is stale";
    }
    face = tracker.next(kImage);
    EXPECT_EQ(tracker.last_lost(), LostReason::check_elsewhere);
    ASSERT_TRUE(face.has_value());
    EXPECT_NEAR(face->points[kOuterEyeLeft].x, 120 + 0.3 * 160, 1e-9);

    // A search that finds nothing (a frontal detector and a turned face) keeps the track.
    for (int frame = 0; frame < 4; ++frame) ASSERT_TRUE(tracker.next(kImage));
    detector.search_blind = true;
    const int before = detector.searches;
    face = tracker.next(kImage);
    EXPECT_EQ(detector.searches, before + 1);
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(face->source, FitSource::tracked);
    EXPECT_EQ(tracker.last_lost(), LostReason::none);
    EXPECT_NEAR(face->points[kOuterEyeLeft].x, 120 + 0.3 * 160, 1e-9);

    // A second empty search in a row gives the track up: the frame has no face.
    for (int frame = 0; frame < 4; ++frame) ASSERT_TRUE(tracker.next(kImage));
    face = tracker.next(kImage);
    EXPECT_FALSE(face.has_value());
    EXPECT_EQ(tracker.last_lost(), LostReason::unverified);
    EXPECT_EQ(tracker.stats().lost[int(LostReason::unverified)], 1);
    detector.search_blind = false;
    face = tracker.next(kImage);
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(face->source, FitSource::detected);
}
