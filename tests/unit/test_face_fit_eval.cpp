// The face fit's ground-truth errors per region (compute/facefit/face_fit_eval.h): the regions
// partition the narrow face area, and a fit that is the truth moved by 1 mm shows that millimetre in
// every region, along the true surface's normal where the surface faces the motion and across it
// where the motion runs along the surface.
#include <set>

#include <glm/gtc/matrix_transform.hpp>

#include "compute/face/face_conformance.h"
#include "compute/facefit/face_fit_eval.h"
#include "face_model_fixture.h"

using namespace headon;

namespace {

const facefit::FaceRegionError& region(const facefit::FaceFitErrors& e, const std::string& name) {
    for (const facefit::FaceRegionError& r : e.regions)
        if (r.name == name) return r;
    throw std::runtime_error("no region " + name);
}

// The truth at a random identity, and a fit that is the same face moved by `shift` (model axes, metres).
facefit::FaceFitErrors shifted_fit_errors(const face::FaceModel& model, const glm::dvec3& shift) {
    const std::vector<double> c = face::random_coefficients(model, 7);
    facefit::FaceFitTruth truth;
    truth.identity.assign(c.begin(), c.begin() + model.identity_count);
    truth.model_to_proxy = glm::translate(glm::dmat4(1.0), glm::dvec3(0.0, -0.045, 0.8));
    facefit::FaceFitResult fit;
    fit.identity = truth.identity;
    fit.model_to_proxy = truth.model_to_proxy * glm::translate(glm::dmat4(1.0), shift);
    fit.initial_model_to_proxy = fit.model_to_proxy;
    const Intrinsics k{.fx = 570.3, .fy = 570.3, .cx = 320, .cy = 240, .width = 640, .height = 480};
    return facefit::evaluate_face_fit(model, fit, truth, k, glm::dmat4(1.0));
}

}  // namespace

TEST(FaceFitEval, RegionsPartitionTheNarrowFaceArea) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const auto regions = facefit::face_error_regions(f->model);
    ASSERT_EQ(regions.size(), 7u);
    EXPECT_EQ(regions.back().first, "all");
    const std::vector<uint32_t> narrow = f->model.region_vertices("narrow_face_area");
    EXPECT_EQ(regions.back().second, narrow);
    std::set<uint32_t> seen;
    size_t total = 0;
    for (size_t i = 0; i + 1 < regions.size(); ++i) {
        EXPECT_GT(regions[i].second.size(), 100u) << regions[i].first;
        total += regions[i].second.size();
        seen.insert(regions[i].second.begin(), regions[i].second.end());
    }
    EXPECT_EQ(total, narrow.size());
    EXPECT_EQ(seen, std::set<uint32_t>(narrow.begin(), narrow.end()));
}

TEST(FaceFitEval, AShiftSplitsIntoNormalAndTangentialError) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const facefit::FaceFitErrors same = shifted_fit_errors(f->model, glm::dvec3(0.0));
    for (const facefit::FaceRegionError& r : same.regions) EXPECT_NEAR(r.mean_mm, 0.0, 1e-6) << r.name;

    // Toward the camera (−z, out of the face) and upward (−y).
    const facefit::FaceFitErrors out = shifted_fit_errors(f->model, glm::dvec3(0.0, 0.0, -0.001));
    const facefit::FaceFitErrors up = shifted_fit_errors(f->model, glm::dvec3(0.0, -0.001, 0.0));
    for (const facefit::FaceFitErrors* e : {&out, &up})
        for (const facefit::FaceRegionError& r : e->regions) {
            EXPECT_NEAR(r.mean_mm, 1.0, 1e-6) << r.name;
            EXPECT_LE(r.normal_mm * r.normal_mm + r.tangential_mm * r.tangential_mm, 1.0 + 1e-6) << r.name;
        }
    // Every part faces the camera, so moving out is outward everywhere (measured +0.26 on the mouth …
    // +0.70 on the forehead; the rest of each millimetre runs along the curved surface). Moving up
    // runs along the surface everywhere (measured 0.80 … 0.96 mm tangential), a little outward where
    // the surface tilts up (forehead +0.28) and inward where it tilts down (jaw −0.31), so that over
    // the whole face it nearly cancels (−0.05).
    for (const facefit::FaceRegionError& r : out.regions) EXPECT_GT(r.normal_mm, 0.2) << r.name;
    for (const facefit::FaceRegionError& r : up.regions) EXPECT_GT(r.tangential_mm, 0.75) << r.name;
    EXPECT_LT(std::abs(region(up, "all").normal_mm), 0.1);
    EXPECT_GT(region(out, "forehead").normal_mm, region(up, "forehead").normal_mm + 0.3);
}
