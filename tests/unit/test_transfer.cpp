// The CPU parts of the blendshape transfer (compute/transfer): the closest point on a triangle in
// closed form, the grid search of the reference against brute force on the ICT face, the feathering
// along a mesh's edges, the region masks on the model, the fit file's errors and the deformation.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "common/transfer_interface.h"
#include "compute/face/blendshape_reference.h"
#include "compute/transfer/feathering.h"
#include "compute/facefit/fit_file.h"
#include "compute/transfer/model_masks.h"
#include "compute/transfer/transfer.h"
#include "compute/transfer/transfer_reference.h"
#include "face_model_fixture.h"
#include "temp_dir.h"

using namespace headon;
using transfer::reference::closest_barycentric;

TEST(TransferReference, ClosestPointOnTriangleInEveryVoronoiRegion) {
    const glm::dvec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
    auto near = [](glm::dvec3 x, glm::dvec3 y) { return glm::length(x - y) < 1e-12; };
    EXPECT_TRUE(near(closest_barycentric({0.2, 0.3, 5}, a, b, c), {0.5, 0.2, 0.3}));  // over the face
    EXPECT_TRUE(near(closest_barycentric({-1, -1, 0}, a, b, c), {1, 0, 0}));          // corner a
    EXPECT_TRUE(near(closest_barycentric({2, -1, 0}, a, b, c), {0, 1, 0}));           // corner b
    EXPECT_TRUE(near(closest_barycentric({-0.5, 3, 1}, a, b, c), {0, 0, 1}));         // corner c
    EXPECT_TRUE(near(closest_barycentric({0.5, -1, 0}, a, b, c), {0.5, 0.5, 0}));     // edge ab
    EXPECT_TRUE(near(closest_barycentric({-1, 0.25, 0}, a, b, c), {0.75, 0, 0.25}));  // edge ac
    EXPECT_TRUE(near(closest_barycentric({1, 1, 0}, a, b, c), {0, 0.5, 0.5}));        // edge bc
    EXPECT_TRUE(near(closest_barycentric({1, 1, 0}, a, a, a), {1, 0, 0}));            // degenerate
}

// The rule the kernel follows (nearest vertex, then its triangles) against the true closest point
// over every triangle, for points scattered up to 4 mm off the ICT face: never closer than the
// truth, the same distance for nearly every point, and never far off.
TEST(TransferReference, GridSearchFindsTheClosestPointOfTheSurface) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    const std::vector<glm::dvec3> neutral = face::reference::evaluate(model, std::vector<double>(model.target_count(), 0.0));
    const std::vector<glm::dvec3> normals = face::reference::vertex_normals(model, neutral);
    auto surface = transfer::build_transfer_surface(model, neutral, std::vector<glm::vec4>(model.vertex_count(), glm::vec4(0.3f)),
                                                    transfer::TransferParams{});
    ASSERT_TRUE(surface.ok()) << surface.error().reason;
    std::mt19937 rng(7);
    std::uniform_int_distribution<uint32_t> pick(0, model.region("face")->vertex_end - 1);
    std::uniform_real_distribution<double> offset(-0.004, 0.004);
    std::vector<glm::vec4> points, point_normals;
    for (int i = 0; i < 300; ++i) {
        const uint32_t v = pick(rng);
        const glm::dvec3 jitter(offset(rng), offset(rng), offset(rng));
        points.emplace_back(glm::vec3(neutral[v] + jitter), 1.0f);
        point_normals.emplace_back(glm::vec3(glm::normalize(normals[v])), 0.0f);
    }
    const auto found = transfer::reference::correspondences(*surface, points, point_normals, 0.005, -1.0);
    int same = 0;
    double worst = 0;
    for (size_t i = 0; i < points.size(); ++i) {
        ASSERT_TRUE(found[i].status & HEADON_TRANSFER_FOUND);
        EXPECT_NEAR(found[i].mask.x, 0.3, 1e-6);  // barycentric weights sum to 1
        const auto truth = transfer::reference::brute_force_closest(*surface, glm::dvec3(points[i]));
        EXPECT_GE(found[i].distance, truth.distance - 1e-12);
        // Within the kernel's tie tolerance (HEADON_TRANSFER_TIE_M): the same point for the rule.
        same += found[i].distance - truth.distance <= HEADON_TRANSFER_TIE_M ? 1 : 0;
        worst = std::max(worst, found[i].distance - truth.distance);
    }
    std::printf("%d of 300 at the true closest distance, worst %.3g m farther\n", same, worst);
    // The nearest vertex's triangles miss the true closest point now and then (measured: 6 of 300,
    // at most 0.24 mm farther): a bound, not the exact answer, so both bars leave room.
    EXPECT_GE(same, 285) << "of 300";
    EXPECT_LT(worst, 0.0005);
}

namespace {

// A strip of 1 mm squares, nx × 2 quads, along x.
io::TriangleMesh strip(uint32_t nx) {
    io::TriangleMesh m;
    for (uint32_t y = 0; y < 3; ++y)
        for (uint32_t x = 0; x <= nx; ++x) m.positions.emplace_back(0.001f * float(x), 0.001f * float(y), 0.0f);
    const uint32_t row = nx + 1;
    for (uint32_t y = 0; y < 2; ++y)
        for (uint32_t x = 0; x < nx; ++x) {
            const uint32_t a = y * row + x;
            m.triangles.push_back({a, a + 1, a + row});
            m.triangles.push_back({a + 1, a + row + 1, a + row});
        }
    return m;
}

}  // namespace

TEST(TransferFeathering, DistanceAlongEdgesFromTheRegionsBorder) {
    const io::TriangleMesh m = strip(20);
    const auto adjacency = transfer::build_adjacency(m.triangles, uint32_t(m.positions.size()));
    std::vector<bool> inside(m.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) inside[v] = m.positions[v].x >= 0.0049f;  // x ≥ 5 mm
    const std::vector<double> d = transfer::distance_to_border(adjacency, m.positions, inside);
    for (size_t v = 0; v < m.positions.size(); ++v) {
        const double x_mm = m.positions[v].x * 1000.0;
        if (!inside[v]) {
            EXPECT_EQ(d[v], 0.0);
            continue;
        }
        // The border vertices are at x = 4 mm; along the x edges the path is straight.
        EXPECT_NEAR(d[v] * 1000.0, x_mm - 4.0, 1e-4) << v;
    }
    EXPECT_EQ(transfer::feather_weight(0.0, 0.01), 0.0f);
    EXPECT_FLOAT_EQ(transfer::feather_weight(0.005, 0.01), 0.5f);
    EXPECT_EQ(transfer::feather_weight(0.02, 0.01), 1.0f);
    // A mesh entirely inside: no border, nothing fades.
    const std::vector<double> none = transfer::distance_to_border(adjacency, m.positions, std::vector<bool>(m.positions.size(), true));
    EXPECT_TRUE(std::isinf(none[0]));
}

TEST(TransferFeathering, OneRingSmoothingKeepsConstantsAndSpreadsASpike) {
    const io::TriangleMesh m = strip(6);
    const auto adjacency = transfer::build_adjacency(m.triangles, uint32_t(m.positions.size()));
    std::vector<float> constant(m.positions.size(), 0.7f);
    transfer::smooth_one_ring(adjacency, constant, 3);
    for (float v : constant) EXPECT_NEAR(v, 0.7f, 1e-6f);
    std::vector<float> spike(m.positions.size(), 0.0f);
    spike[10] = 1.0f;  // the middle row
    transfer::smooth_one_ring(adjacency, spike, 1);
    EXPECT_FLOAT_EQ(spike[10], 1.0f / float(adjacency.of(10).size() + 1));
    for (uint32_t u : adjacency.of(10)) EXPECT_GT(spike[u], 0.0f);
}

TEST(TransferMasks, EyesOnTheirEyeballsAndTheMouthBetweenTheLips) {
    HEADON_REQUIRE_FACE_MODEL(f);
    const face::FaceModel& model = f->model;
    const std::vector<glm::dvec3> neutral = face::reference::evaluate(model, std::vector<double>(model.target_count(), 0.0));
    auto masks = transfer::model_region_masks(model, neutral, transfer::TransferParams{});
    ASSERT_TRUE(masks.ok()) << masks.error().reason;
    auto mean_x = [&](int channel) {
        double sum = 0, total = 0;
        for (uint32_t v = 0; v < model.vertex_count(); ++v) sum += (*masks)[v][channel] * neutral[v].x, total += (*masks)[v][channel];
        return total > 0 ? sum / total : NAN;
    };
    auto region_x = [&](const char* name) {
        double sum = 0;
        for (uint32_t v : model.region_vertices(name)) sum += neutral[v].x;
        return sum / double(model.region_vertices(name).size());
    };
    EXPECT_NEAR(mean_x(transfer::eye_left), region_x("eyeball_left"), 0.01);
    EXPECT_NEAR(mean_x(transfer::eye_right), region_x("eyeball_right"), 0.01);
    // The lip landmarks 62 and 66 (inner lip, middle) lie in the mouth mask; the back of the head in no mask.
    for (int l : {62, 66}) EXPECT_EQ((*masks)[model.landmarks.multi_pie_68[size_t(l)]][transfer::mouth_interior], 1.0f);
    for (uint32_t v : model.region_vertices("head_and_neck")) ASSERT_EQ((*masks)[v], glm::vec4(0.0f)) << v;
}

TEST(TransferFitFile, ErrorsNameTheFileAndTheField) {
    test::TempDir dir;
    face::FaceModel model;
    model.identity_count = 2;
    model.expression_count = 1;
    auto write = [&](const std::string& name, const std::string& text) {
        const auto p = dir.path() / name;
        std::ofstream(p) << text;
        return p;
    };
    const std::string pose = R"("model_to_proxy": [[1,0,0,0],[0,1,0,0],[0,0,1,0.5],[0,0,0,1]])";
    auto good = facefit::read_face_fit(write("good.json", "{" + pose + R"(, "identity": [0.5, -1], "expression": [0.25]})"), model);
    ASSERT_TRUE(good.ok()) << good.error().reason;
    EXPECT_EQ(good->fit.identity, (std::vector<double>{0.5, -1}));
    EXPECT_EQ(good->fit.model_to_proxy[3][2], 0.5);
    EXPECT_FALSE(good->frontal_frame);
    auto framed = facefit::read_face_fit(write("framed.json", "{" + pose + R"(, "identity": [0.5, -1], "expression": [0.25], "frontal_frame": 7})"), model);
    ASSERT_TRUE(framed.ok()) << framed.error().reason;
    EXPECT_EQ(framed->frontal_frame, 7u);
    auto reason = [&](const std::string& name, const std::string& text) {
        auto r = facefit::read_face_fit(write(name, text), model);
        return r.ok() ? std::string("accepted") : r.error().reason;
    };
    EXPECT_NE(facefit::read_face_fit(dir.path() / "none.json", model).error().reason.find("none.json' does not exist"), std::string::npos);
    EXPECT_NE(reason("cut.json", "{" + pose).find("not a JSON object"), std::string::npos);
    EXPECT_NE(reason("frame.json", "{" + pose + R"(, "identity": [0, 0], "expression": [0], "frontal_frame": -1})").find("frontal_frame"),
              std::string::npos);
    EXPECT_NE(reason("count.json", "{" + pose + R"(, "identity": [0.5], "expression": [0.25]})").find("'identity' has 1 values"),
              std::string::npos);
    EXPECT_NE(reason("nopose.json", R"({"identity": [0, 0], "expression": [0]})").find("model_to_proxy"), std::string::npos);
    EXPECT_NE(reason("skew.json", R"({"model_to_proxy": [[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]], "identity": [0, 0], "expression": [0]})")
                  .find("model_to_proxy"),
              std::string::npos);
}

TEST(TransferDeform, RestPlusWeightsOverTheRestExpression) {
    io::MorphTargets m;
    m.names = {"a", "b"};
    m.rest_weights = {0.5, 0.0};
    m.vertices = {1};
    m.deltas = {{0.01f, 0, 0}, {0, 0.02f, 0}};
    const std::vector<glm::vec3> rest = {{0, 0, 0}, {1, 1, 1}};
    const std::vector<double> at_rest = {0.5, 0.0}, opened = {1.0, 0.5};
    EXPECT_EQ(transfer::deform(rest, m, at_rest), rest);
    const auto d = transfer::deform(rest, m, opened);
    EXPECT_EQ(d[0], rest[0]);
    EXPECT_NEAR(d[1].x, 1.005f, 1e-6f);
    EXPECT_NEAR(d[1].y, 1.01f, 1e-6f);
}
