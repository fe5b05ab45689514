// The double-precision ICP reference on synthetic scenes with known motion: exact depth and texture
// rendered by ray casting, so any error left after alignment is the algorithm's, not the data's.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "compute/icp/icp_reference.h"
#include "engine/util/rotation.h"

namespace headon::icp::reference {
namespace {

using depth::DepthParams;
using depth::reference::FramePyramid;

const Intrinsics kinect{585, 585, 320, 240, 640, 480};

struct Plane {
    glm::dvec3 n;  // n·X = d
    double d;
};

// The inside corner of a box, x, y, z ≥ 0: seen from inside, a ray leaves through the nearest plane
// ahead of it. Viewed along the diagonal every wall is at 55° incidence, so all six motions are
// well constrained (a room seen head-on would leave floor and ceiling at grazing angles).
const std::vector<Plane> corner = {{{1, 0, 0}, 0.0}, {{0, 1, 0}, 0.0}, {{0, 0, 1}, 0.0}};

// Camera at `eye` looking at `at`, OpenCV axes (x right, y down, z forward), world "up" = +y.
glm::dmat4 look_at(const glm::dvec3& eye, const glm::dvec3& at) {
    const glm::dvec3 z = glm::normalize(at - eye);
    const glm::dvec3 x = glm::normalize(glm::cross(glm::dvec3(0, -1, 0), z));
    const glm::dvec3 y = glm::cross(z, x);
    glm::dmat4 m(1.0);
    m[0] = glm::dvec4(x, 0);
    m[1] = glm::dvec4(y, 0);
    m[2] = glm::dvec4(z, 0);
    m[3] = glm::dvec4(eye, 1);
    return m;
}

const glm::dmat4 corner_view = look_at({1.5, 1.4, 1.6}, {0.1, 0.05, 0.0});

double texture(const glm::dvec3& p) {
    return 0.5 + 0.2 * std::sin(9 * p.x + 2 * p.z) * std::cos(7 * p.y + 1) + 0.15 * std::sin(11 * p.z - 5 * p.y);
}

// Depth and intensity of the scene through each pixel centre, camera at `world_from_camera`.
struct Render {
    Image<double> depth;
    Image<double> intensity;
};

Render render(const std::vector<Plane>& planes, const glm::dmat4& world_from_camera, const Intrinsics& k) {
    Render out{Image<double>(k.width, k.height), Image<double>(k.width, k.height, 0.5)};
    const glm::dmat3 rot(world_from_camera);
    const glm::dvec3 origin(world_from_camera[3]);
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const glm::dvec3 dir = rot * glm::dvec3((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0);
            double best = 1e30;
            for (const Plane& p : planes) {
                const double denom = glm::dot(p.n, dir);
                if (std::abs(denom) < 1e-12) continue;
                const double t = (p.d - glm::dot(p.n, origin)) / denom;
                if (t > 0 && t < best) best = t;
            }
            if (best > 10) continue;
            out.depth.at(x, y) = best;  // the ray has camera z = 1, so t is the depth
            out.intensity.at(x, y) = texture(origin + best * dir);
        }
    return out;
}

// build_pyramid without the uint16 quantisation and the bilateral filter, which would blur the exact
// geometry the tests want to recover to 1e-4.
FramePyramid exact_pyramid(const Render& r, const Intrinsics& k, const DepthParams& params) {
    using namespace depth::reference;
    FramePyramid p;
    for (int l = 0; l < params.levels; ++l) {
        p.intrinsics.push_back(k.at_level(l));
        p.depth.push_back(l == 0 ? r.depth : downsample(p.depth.back(), params));
        p.vertices.push_back(vertex_map(p.depth.back(), p.intrinsics.back()));
        p.normals.push_back(normal_map(p.vertices.back(), params));
        p.intensity.push_back(l == 0 ? r.intensity : downsample_intensity(p.intensity.back()));
        p.gradient.push_back(intensity_gradient(p.intensity.back()));
    }
    return p;
}

glm::dmat4 make_pose(double angle_rad, glm::dvec3 axis, glm::dvec3 t) {
    glm::dmat4 m = glm::rotate(glm::dmat4(1.0), angle_rad, glm::normalize(axis));
    m[3] = glm::dvec4(t, 1.0);
    return m;
}

double rotation_error(const glm::dmat4& a, const glm::dmat4& b) {
    return rotation_angle_rad(glm::transpose(glm::dmat3(a)) * glm::dmat3(b));
}

double translation_error(const glm::dmat4& a, const glm::dmat4& b) {
    return glm::length(glm::dvec3(a[3]) - glm::dvec3(b[3]));
}

// Renders target and source views of `planes` with target_from_source = motion and aligns them.
glm::dmat4 align_synthetic(const std::vector<Plane>& planes, const glm::dmat4& world_from_target,
                           const glm::dmat4& motion, const IcpParams& icp) {
    const DepthParams dp;
    const glm::dmat4 world_from_source = world_from_target * motion;
    const FramePyramid target = exact_pyramid(render(planes, world_from_target, kinect), kinect, dp);
    const FramePyramid source = exact_pyramid(render(planes, world_from_source, kinect), kinect, dp);
    return align(source, target, glm::dmat4(1.0), icp);
}

TEST(IcpReference, ApplyIncrementMatchesRodrigues) {
    const glm::dvec3 axis = glm::normalize(glm::dvec3(0.2, -0.7, 0.4));
    const glm::dmat4 base = make_pose(0.4, {1, 2, 3}, {0.3, -0.1, 1.2});
    for (double angle : {0.0, 1e-8, 1e-4, 0.05, 0.7, 2.5}) {
        const glm::dvec3 w = angle * axis;
        const glm::dvec3 tau(0.01, -0.02, 0.03);
        const glm::dmat4 got = apply_increment(base, {w.x, w.y, w.z, tau.x, tau.y, tau.z});
        glm::dmat4 inc = glm::rotate(glm::dmat4(1.0), angle, axis);
        inc[3] = glm::dvec4(tau, 1.0);
        const glm::dmat4 want = inc * base;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) ASSERT_NEAR(got[c][r], want[c][r], 1e-14) << angle;
    }
}

TEST(IcpReference, SolveSolvesTheNormalEquations) {
    // A = MᵀM + I with a fixed pseudo-random M is well conditioned and positive definite.
    double m[8][6];
    uint32_t s = 7;
    for (auto& row : m)
        for (double& v : row) {
            s = s * 1664525u + 1013904223u;
            v = double(s >> 8) / double(1 << 24) - 0.5;
        }
    double a[6][6] = {};
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
            for (auto& row : m) a[i][j] += row[i] * row[j];
            if (i == j) a[i][j] += 1;
        }
    NormalEquations eq;
    int k = 0;
    for (int i = 0; i < 6; ++i)
        for (int j = i; j < 6; ++j) eq.ata[size_t(k++)] = a[i][j];
    eq.atb = {0.3, -0.2, 0.1, 0.5, -0.4, 0.05};
    eq.count = 1000;
    const auto xi = solve(eq);
    ASSERT_TRUE(xi.has_value());
    for (int i = 0; i < 6; ++i) {
        double ax = 0;
        for (int j = 0; j < 6; ++j) ax += a[i][j] * (*xi)[size_t(j)];
        EXPECT_NEAR(ax, -eq.atb[size_t(i)], 1e-12);
    }
}

TEST(IcpReference, SolveRefusesDegenerateSystems) {
    NormalEquations eq;
    eq.count = 1000;
    EXPECT_FALSE(solve(eq).has_value());  // A = 0

    // Identity A but too few inliers.
    int k = 0;
    for (int i = 0; i < 6; ++i)
        for (int j = i; j < 6; ++j) eq.ata[size_t(k++)] = i == j ? 1.0 : 0.0;
    eq.count = min_inliers - 1;
    EXPECT_FALSE(solve(eq).has_value());
    eq.count = min_inliers;
    EXPECT_TRUE(solve(eq).has_value());

    // A single plane leaves three motions free: its normal equations are singular.
    const DepthParams dp;
    const std::vector<Plane> wall = {{glm::normalize(glm::dvec3(0.2, 0.1, 1)), 2.0}};
    const FramePyramid f = exact_pyramid(render(wall, glm::dmat4(1.0), kinect), kinect, dp);
    const NormalEquations plane_eq = accumulate(f, f, 0, glm::dmat4(1.0), IcpParams{});
    EXPECT_GT(plane_eq.count, 100000);
    EXPECT_FALSE(solve(plane_eq).has_value());
}

TEST(IcpReference, IdenticalFramesGiveZeroResidual) {
    const DepthParams dp;
    const FramePyramid f = exact_pyramid(render(corner, corner_view, kinect), kinect, dp);
    for (Method method : {Method::point_to_plane, Method::hybrid}) {
        IcpParams icp;
        icp.method = method;
        const NormalEquations eq = accumulate(f, f, 0, glm::dmat4(1.0), icp);
        EXPECT_GT(eq.count, 0.95 * 638 * 478);  // everything but borders and creases
        EXPECT_NEAR(eq.sq_residual, 0.0, 1e-20);
        for (double b : eq.atb) EXPECT_NEAR(b, 0.0, 1e-6);  // sub-ulp projection error × 3·10⁵ rows
        const auto xi = solve(eq);
        ASSERT_TRUE(xi.has_value());
        for (double v : *xi) EXPECT_NEAR(v, 0.0, 1e-9);
    }
}

TEST(IcpReference, PointToPlaneRecoversRigidMotion) {
    const glm::dmat4 motion = make_pose(0.035, {0.4, -1, 0.3}, {0.03, -0.015, 0.04});  // 2°, 5 cm
    IcpParams icp;
    const glm::dmat4 got = align_synthetic(corner, corner_view, motion, icp);
    EXPECT_LT(rotation_error(got, motion), 1e-4);
    EXPECT_LT(translation_error(got, motion), 1e-4);
    // Sanity: the motion is far above the tolerance, so this is not the identity passing.
    EXPECT_GT(translation_error(glm::dmat4(1.0), motion), 0.05);
}

TEST(IcpReference, HybridRecoversRigidMotion) {
    const glm::dmat4 motion = make_pose(0.035, {0.4, -1, 0.3}, {0.03, -0.015, 0.04});
    IcpParams icp;
    icp.method = Method::hybrid;
    const glm::dmat4 got = align_synthetic(corner, corner_view, motion, icp);
    EXPECT_LT(rotation_error(got, motion), 1e-4);
    EXPECT_LT(translation_error(got, motion), 1e-4);
}

TEST(IcpReference, PhotometricTermConstrainsAFlatTexturedWall) {
    // A single wall: geometry cannot see sliding along it, the texture can.
    const std::vector<Plane> wall = {{glm::normalize(glm::dvec3(0.1, -0.1, 1)), 1.5}};
    const glm::dmat4 motion = make_pose(0.01, {0.1, -0.1, 1}, {0.012, -0.008, 0.0});
    IcpParams icp;
    const glm::dmat4 geometric = align_synthetic(wall, glm::dmat4(1.0), motion, icp);
    EXPECT_GT(translation_error(geometric, motion), 0.01);  // stays put: every system is singular
    icp.method = Method::hybrid;
    const glm::dmat4 hybrid = align_synthetic(wall, glm::dmat4(1.0), motion, icp);
    EXPECT_LT(rotation_error(hybrid, motion), 1e-4);
    EXPECT_LT(translation_error(hybrid, motion), 1e-4);
}

// The production path: millimetre depth, bilateral filter, 8-bit colour through build_pyramid.
TEST(IcpReference, FullPipelineOnQuantisedInput) {
    const DepthParams dp;
    const glm::dmat4 motion = make_pose(0.035, {0.4, -1, 0.3}, {0.03, -0.015, 0.04});
    auto frame = [&](const glm::dmat4& world_from_camera) {
        const Render r = render(corner, world_from_camera, kinect);
        Image<uint16_t> raw(kinect.width, kinect.height);
        Image<glm::u8vec3> rgb(kinect.width, kinect.height);
        for (size_t i = 0; i < raw.pixels.size(); ++i) {
            raw.pixels[i] = uint16_t(std::lround(r.depth.pixels[i] * 1000.0));
            rgb.pixels[i] = glm::u8vec3(uint8_t(std::lround(r.intensity.pixels[i] * 255.0)));
        }
        return depth::reference::build_pyramid(raw, &rgb, kinect, dp);
    };
    const FramePyramid target = frame(corner_view), source = frame(corner_view * motion);
    for (Method method : {Method::point_to_plane, Method::hybrid}) {
        IcpParams icp;
        icp.method = method;
        const glm::dmat4 got = align(source, target, glm::dmat4(1.0), icp);
        EXPECT_LT(rotation_error(got, motion), 2e-4) << int(method);
        EXPECT_LT(translation_error(got, motion), 5e-4) << int(method);
    }
}

TEST(IcpReference, RejectsFarCorrespondences) {
    const DepthParams dp;
    IcpParams icp;
    // A fronto-parallel wall pushed back by 1.5× max_distance_m: every pair is at least that far apart.
    const std::vector<Plane> wall = {{{0, 0, 1}, 2.0}};
    const FramePyramid flat = exact_pyramid(render(wall, glm::dmat4(1.0), kinect), kinect, dp);
    glm::dmat4 far(1.0);
    far[3] = glm::dvec4(0, 0, 1.5 * icp.max_distance_m, 1);
    EXPECT_EQ(accumulate(flat, flat, 0, far, icp).count, 0);
    far[3] = glm::dvec4(0, 0, 0.5 * icp.max_distance_m, 1);
    EXPECT_GT(accumulate(flat, flat, 0, far, icp).count, 0.9 * 640 * 480);

    // Turning by 45° about the world diagonal tilts each wall normal of the corner by 36.4° > 30°:
    // all rejected except a few mixed normals on the creases.
    const FramePyramid box = exact_pyramid(render(corner, corner_view, kinect), kinect, dp);
    const glm::dvec3 diagonal = glm::transpose(glm::dmat3(corner_view)) * glm::dvec3(1, 1, 1);
    const glm::dmat4 turn = make_pose(glm::radians(45.0), diagonal, {0, 0, 0});
    EXPECT_LT(accumulate(box, box, 0, turn, icp).count, 0.01 * 640 * 480);
}

}  // namespace
}  // namespace headon::icp::reference
