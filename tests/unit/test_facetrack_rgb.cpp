// The RGB-only face tracker's pieces without a GPU: the 2-D landmark term's CPU reference in closed
// form (its energy is the reprojection error in px², the jaw only across its contour), the records
// built from detected landmarks, and the PnP start.
#include <cmath>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/facetrack/landmark_start.h"
#include "compute/facetrack/photometric_model.h"
#include "compute/facetrack/track_eval.h"
#include "compute/facetrack/track_reference.h"
#include "compute/facetrack/track_rgb_passes.h"
#include "face_model_fixture.h"

using namespace headon;

namespace {

// Square pixels: the term converts metres to pixels with √(fx·fy), exact only when fx = fy (webcams).
const Intrinsics k_camera{.fx = 500, .fy = 500, .cx = 320, .cy = 240, .width = 640, .height = 480};
const Intrinsics k_pnp_camera{.fx = 500, .fy = 520, .cx = 318, .cy = 243, .width = 640, .height = 480};

// The energy the face fit's rows give a constraint at p (compute/facefit: pw |p − t|² + nw (n·(p − t))²).
double energy(const facefit::reference::Constraint& c, glm::dvec3 p) {
    const glm::dvec3 e = p - c.target;
    return c.point_weight * glm::dot(e, e) + c.plane_weight * glm::dot(c.normal, e) * glm::dot(c.normal, e);
}

double landmark_energy(glm::dvec3 p, const facetrack::reference::Landmark2d& l, double robust_px = 0) {
    const std::vector<glm::dvec3> positions{p};
    const std::vector<uint32_t> vertices{0};
    const std::vector<facetrack::reference::Landmark2d> landmarks{l};
    const auto c = facetrack::reference::landmark_2d_constraints(glm::dmat4(1.0), positions, vertices, 0, landmarks,
                                                                 k_camera, robust_px, 0.05);
    return energy(c[0], p);
}

}  // namespace

TEST(FaceTrackRgbReference, PointLandmarkEnergyIsTheReprojectionErrorInPixels) {
    // A vertex 0.9 m away, 3 px right and 4 px below its landmark: 25 px² (first order in the angle).
    const glm::dvec3 p(0.05, -0.02, 0.9);
    const glm::dvec2 projected(k_camera.fx * p.x / p.z + k_camera.cx, k_camera.fy * p.y / p.z + k_camera.cy);
    facetrack::reference::Landmark2d l{.pixel = projected - glm::dvec2(3, 4), .weight = 2.0};
    EXPECT_NEAR(landmark_energy(p, l), 2.0 * 25.0, 2.0 * 25.0 * 0.01);
    // On the ray: no energy, whatever the depth (RGB-only cannot see it).
    l.pixel = projected;
    EXPECT_NEAR(landmark_energy(p, l), 0.0, 1e-9);
    EXPECT_NEAR(landmark_energy(p * 1.3, l), 0.0, 1e-9);
    // Cauchy at 5 px of a 5 px error halves the weight.
    l.pixel = projected - glm::dvec2(3, 4);
    EXPECT_NEAR(landmark_energy(p, l, 5.0), 25.0, 25.0 * 0.01);
    // Unused, or behind the near limit: nothing.
    l.weight = 0;
    EXPECT_EQ(landmark_energy(p, l), 0.0);
    l.weight = 1;
    EXPECT_EQ(landmark_energy(glm::dvec3(0, 0, 0.01), l), 0.0);
}

TEST(FaceTrackRgbReference, ContourLandmarkPullsOnlyAcrossItsContour) {
    const glm::dvec3 p(-0.06, 0.04, 0.8);
    const glm::dvec2 projected(k_camera.fx * p.x / p.z + k_camera.cx, k_camera.fy * p.y / p.z + k_camera.cy);
    facetrack::reference::Landmark2d l{.weight = 1.0, .contour = true, .tangent = {0.0, 1.0}};
    l.pixel = projected + glm::dvec2(0, 6);  // along a vertical contour: free
    EXPECT_NEAR(landmark_energy(p, l), 0.0, 1e-6);
    l.pixel = projected + glm::dvec2(2, 0);  // across it: 4 px²
    EXPECT_NEAR(landmark_energy(p, l), 4.0, 4.0 * 0.01);
    l.pixel = projected + glm::dvec2(2, 6);
    EXPECT_NEAR(landmark_energy(p, l), 4.0, 4.0 * 0.02);
}

TEST(FaceTrackRgbRecords, JawIsAContourWithUnitTangentsAndMissingPointsAreUnused) {
    landmarks::LandmarkPoints points{};
    for (size_t l = 0; l < points.size(); ++l) points[l] = {100.0 + 3.0 * double(l), 200.0 + (l < 17 ? 2.0 * double(l) : 0.0)};
    points[30] = {NAN, NAN};
    facetrack::FaceTrackParams params;
    const auto records = facetrack::landmark_2d_records(points, params);
    ASSERT_EQ(records.size(), 68u);
    for (size_t l = 0; l < 17; ++l) {
        EXPECT_EQ(records[l].contour, 1.0f) << l;
        EXPECT_NEAR(glm::length(records[l].tangent), 1.0, 1e-6) << l;
        EXPECT_NEAR(records[l].tangent.x, 3.0 / std::sqrt(13.0), 1e-6) << l;
        EXPECT_FLOAT_EQ(records[l].weight, params.jaw_weight_fraction) << l;
    }
    EXPECT_EQ(records[17].contour, 0.0f);
    EXPECT_EQ(records[17].weight, 1.0f);
    EXPECT_EQ(records[30].weight, 0.0f);
}

TEST(FaceTrackRgbStart, PnpRecoversAKnownPoseFromExactLandmarks) {
    // A face-sized, non-planar cloud (±7 cm wide, 4 cm deep), seen 0.7 m away, turned 20°.
    std::vector<glm::dvec3> vertices;
    for (int i = 0; i < 68; ++i) {
        const double a = 0.37 * i, b = 0.91 * i;
        vertices.emplace_back(0.07 * std::sin(a), 0.08 * std::cos(b), 0.04 * std::cos(a + b));
    }
    const glm::dmat4 pose = glm::translate(glm::dmat4(1.0), glm::dvec3(0.03, -0.01, 0.7)) *
                            glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::normalize(glm::dvec3(0.3, 1, 0.1)));
    landmarks::LandmarkPoints points{};
    for (size_t l = 0; l < points.size(); ++l) {
        const glm::dvec3 p(pose * glm::dvec4(vertices[l], 1.0));
        points[l] = {k_pnp_camera.fx * p.x / p.z + k_pnp_camera.cx, k_pnp_camera.fy * p.y / p.z + k_pnp_camera.cy};
    }
    const auto start = facetrack::landmark_pnp_start(vertices, points, k_pnp_camera);
    ASSERT_TRUE(start);
    EXPECT_EQ(start->used, 51u);  // the jaw (0–16) is left out
    EXPECT_LT(start->rms_px, 1e-6);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 3; ++r) EXPECT_NEAR(start->model_to_camera[c][r], pose[c][r], 1e-6) << c << "," << r;
    // Too few finite landmarks: no start.
    for (size_t l = 17; l < 63; ++l) points[l] = {NAN, NAN};
    EXPECT_FALSE(facetrack::landmark_pnp_start(vertices, points, k_pnp_camera));
}

TEST(FaceTrackRgbAgreement, MeasuresDistanceToTheDetectorAndJitterOnStillFramesOnly) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    // Five tracked frames of a still model; the detector's points 2 px to the right of its landmarks,
    // moving 0.5 px (still) then 4 px (not still) between frames; frame 4 has no detection.
    std::vector<facetrack::TrackedFace> tracked(5);
    for (auto& t : tracked) {
        t.tracked = true;
        t.model_to_camera = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, 0.0, 0.8));
        t.identity.assign(model.identity_count, 0.0);
        t.expression.assign(model.expression_count, 0.0);
    }
    tracked[2].model_to_camera = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0016, 0.0, 0.8));  // 1 px at 0.8 m
    const landmarks::LandmarkPoints at_rest = facetrack::project_model_landmarks(model, tracked[0], k_camera);
    std::vector<std::optional<landmarks::LandmarkPoints>> detected(5);
    const double shifts[4] = {2.0, 2.5, 3.0, 7.0};
    for (size_t i = 0; i < 4; ++i) {
        landmarks::LandmarkPoints p = at_rest;
        for (auto& q : p) q.x += shifts[i];
        detected[i] = p;
    }
    const facetrack::DetectorAgreement a = facetrack::evaluate_against_detector(model, k_camera, detected, tracked, 1.0);
    EXPECT_EQ(a.frames, 4u);
    // Frames 0–3: 2, 2.5, 2 (the model moved 1 px toward the points), 7 px.
    EXPECT_NEAR(a.landmark_px_mean, (2.0 + 2.5 + 2.0 + 7.0) / 4.0, 0.1);  // ~1 px: the landmarks lie at slightly different depths
    // Still: frames 1 and 2 (dlib moved 0.5 px); frame 3 moved 4 px. The model moved 0 then 1 px.
    EXPECT_EQ(a.still_frames, 2u);
    EXPECT_NEAR(a.detector_jitter_px, 0.5, 1e-9);
    EXPECT_NEAR(a.jitter_px, 0.5, 0.1);
}

namespace {

// A frame whose colour is linear in the pixel position: I_c = 0.2 + 0.1 c + a_c u + b_c v.
facetrack::PhotometricFrame linear_frame(int width, int height, glm::dvec3 a, glm::dvec3 b) {
    facetrack::PhotometricFrame f{width, height, {}};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const double u = x + 0.5, v = y + 0.5;
            glm::dvec3 i;
            for (int c = 0; c < 3; ++c) i[c] = 0.2 + 0.1 * c + a[c] * u + b[c] * v;
            f.records.emplace_back(glm::vec3(i), 0.0f);
            f.records.emplace_back(glm::vec3(a), 0.0f);
            f.records.emplace_back(glm::vec3(b), 0.0f);
        }
    return f;
}

}  // namespace

TEST(FaceTrackRgbPhotometric, SamplesBilinearlyAtPixelCentresPlusAHalf) {
    const auto f = linear_frame(20, 10, {0.01, 0.002, -0.003}, {0.004, -0.001, 0.002});
    const auto s = facetrack::sample_photometric(f, {7.25, 3.8});
    ASSERT_TRUE(s.inside);
    for (int c = 0; c < 3; ++c) {
        const double a[3] = {0.01, 0.002, -0.003}, b[3] = {0.004, -0.001, 0.002};
        EXPECT_NEAR(s.colour[c], 0.2 + 0.1 * c + a[c] * 7.25 + b[c] * 3.8, 1e-6);
        EXPECT_NEAR(s.gx[c], a[c], 1e-7);
    }
    EXPECT_FALSE(facetrack::sample_photometric(f, {0.2, 3.0}).inside);   // left of the first texel centre
    EXPECT_FALSE(facetrack::sample_photometric(f, {19.8, 3.0}).inside);  // right of the last
}

TEST(FaceTrackRgbPhotometric, ConstraintEnergyIsTheWeightedResidualAndItsRowPredictsTheChange) {
    // On a linear image the residual's change with the vertex position is the constraint's
    // linearisation up to the projection's curvature (second order in the step).
    const auto f = linear_frame(640, 480, {0.002, -0.001, 0.0015}, {0.001, 0.002, -0.0005});
    const glm::dvec3 p(0.04, -0.03, 0.8);
    const std::vector<glm::dvec3> positions{p};
    const std::vector<uint32_t> vertices{0, 0, 0};
    const std::vector<glm::dvec4> appearance{{0.6, 0.5, 0.4, 1.0}};
    const facetrack::reference::PhotometricRule rule{.weight = 2.0, .robust_scale = 0, .min_gradient = 0.1};
    auto residuals = [&](glm::dvec3 q) {
        const auto s = facetrack::sample_photometric(f, {k_camera.fx * q.x / q.z + k_camera.cx, k_camera.fy * q.y / q.z + k_camera.cy});
        return glm::dvec3(appearance[0]) - s.colour;
    };
    const auto c = facetrack::reference::photometric_constraints(glm::dmat4(1.0), positions, vertices, 0, appearance,
                                                                 f.records, k_camera, rule);
    ASSERT_EQ(c.size(), 3u);
    const glm::dvec3 r = residuals(p);
    const glm::dvec3 step(0.001, -0.0005, 0.002);
    const glm::dvec3 r_moved = residuals(p + step);
    for (int k = 0; k < 3; ++k) {
        ASSERT_GT(c[size_t(k)].plane_weight, 0.0);
        const double projected = glm::dot(c[size_t(k)].normal, p - c[size_t(k)].target);
        EXPECT_NEAR(c[size_t(k)].plane_weight * projected * projected, rule.weight * r[k] * r[k], 1e-9) << k;
        // √(w) n̂·δ = √W (∂r/∂p)·δ.
        const double predicted = std::sqrt(c[size_t(k)].plane_weight / rule.weight) * glm::dot(c[size_t(k)].normal, step);
        EXPECT_NEAR(r[k] + predicted, r_moved[k], 1e-2 * std::abs(r_moved[k] - r[k]) + 1e-6) << k;  // curvature: ~δz/z
    }
    // Invisible: nothing.
    const std::vector<glm::dvec4> hidden{{0.6, 0.5, 0.4, 0.0}};
    const auto none = facetrack::reference::photometric_constraints(glm::dmat4(1.0), positions, vertices, 0, hidden,
                                                                    f.records, k_camera, rule);
    for (const auto& k : none) EXPECT_EQ(k.plane_weight, 0.0);
}

TEST(FaceTrackRgbPhotometric, LightingFitRecoversKnownShAndAlbedoDividesItOut) {
    // Vertices whose normals cover the front hemisphere, unit albedo, lit by known SH: the fit returns it;
    // then a vertex's albedo is its colour over that shading.
    raster::ShCoefficients truth{};
    truth[0] = {0.8, 0.7, 0.6};
    raster::add_directional_light(truth, glm::normalize(glm::dvec3(0.3, -0.5, -1.0)), {0.5, 0.45, 0.4});
    facetrack::PhotometricModel::View view;
    std::vector<uint32_t> vertices;
    for (int i = 0; i < 200; ++i) {
        const double a = 0.1 * i, b = 0.37 * i;
        const glm::dvec3 n = glm::normalize(glm::dvec3(std::sin(a) * 2.5, std::cos(b) * 2.5, -1.0));  // a face's spread of normals
        const std::array<double, 9> y = raster::sh_basis(n);
        glm::dvec3 colour(0.0);
        for (size_t k = 0; k < 9; ++k) colour += y[k] * truth[k];
        vertices.push_back(uint32_t(i));
        view.positions.emplace_back(0.0, 0.0, 0.8);
        view.normals.push_back(n);
        view.samples.push_back({true, colour, glm::dvec3(0.0), glm::dvec3(0.0)});
        view.visible.push_back(true);
    }
    facetrack::PhotometricModel model(vertices, 1, 0.3);
    const raster::ShCoefficients fitted = model.fit_lighting(view);
    for (int i = 0; i < 200; i += 17) {
        const std::array<double, 9> y = raster::sh_basis(view.normals[size_t(i)]);
        glm::dvec3 s(0.0);
        for (size_t k = 0; k < 9; ++k) s += y[k] * fitted[k];
        EXPECT_NEAR(s.x, view.samples[size_t(i)].colour.x, 1e-3) << i;  // shading reproduced (the ridge: ~1e-4)
    }
    EXPECT_FALSE(model.has_albedo());
    model.add_albedo_frame(view, fitted);
    EXPECT_TRUE(model.albedo_fixed());
    const std::vector<glm::vec4> appearance = model.appearance(view, fitted);
    for (int i = 0; i < 200; i += 23) {
        EXPECT_EQ(appearance[size_t(i)].w, 1.0f);
        EXPECT_NEAR(appearance[size_t(i)].y, view.samples[size_t(i)].colour.y, 1e-5) << i;  // albedo 1 × shading
    }
}
