// The double-precision TSDF and marching-cubes references (compute/tsdf/tsdf_reference.h,
// compute/mesh/mc_reference.h) against closed forms, on the CPU: a plane's projective TSDF, running
// average and weight cap, band allocation bracketing, ray casting a plane and a sphere, and
// marching cubes on both.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/mesh/mc_reference.h"
#include "compute/tsdf/tsdf_reference.h"

using namespace headon;
using namespace headon::tsdf;

namespace {

Intrinsics small_camera() { return {.fx = 150, .fy = 150, .cx = 80, .cy = 60, .width = 160, .height = 120}; }

Image<double> plane_depth(const Intrinsics& k, double z) { return Image<double>(k.width, k.height, z); }

// Depth of a sphere (centre c, radius r) seen from the origin; 0 where the ray misses.
double sphere_hit(const glm::dvec3& ray, const glm::dvec3& c, double r) {
    const double b = glm::dot(ray, c), disc = b * b - (glm::dot(c, c) - r * r);
    return disc < 0 ? 0.0 : b - std::sqrt(disc);  // distance along the unit ray
}
glm::dvec3 pixel_ray(const Intrinsics& k, int x, int y) {
    return glm::normalize(glm::dvec3((x + 0.5 - k.cx) / k.fx, (y + 0.5 - k.cy) / k.fy, 1.0));
}
Image<double> sphere_depth(const Intrinsics& k, const glm::dvec3& c, double r) {
    Image<double> depth(k.width, k.height, 0.0);
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const glm::dvec3 ray = pixel_ray(k, x, y);
            depth.at(x, y) = sphere_hit(ray, c, r) * ray.z;
        }
    return depth;
}

TsdfParams params_at(double voxel) {
    TsdfParams p;
    p.voxel_size_m = float(voxel);
    return p;
}

}  // namespace

TEST(TsdfReference, PlaneIsTheTruncatedProjectiveDistance) {
    const Intrinsics k = small_camera();
    const double z_plane = 0.5037;
    reference::Volume volume{.params = params_at(0.01)};
    const double voxel = volume.params.voxel_size_m, mu = volume.params.truncation();  // as the float parameters are
    reference::integrate(volume, plane_depth(k, z_plane), nullptr, k, glm::dmat4(1.0));
    ASSERT_FALSE(volume.blocks.empty());
    int checked = 0;
    for (const auto& [key, block] : volume.blocks)
        for (int i = 0; i < 512; ++i) {
            const reference::Voxel& v = block->voxels[i];
            if (v.weight == 0 || v.ambiguous) continue;
            const glm::ivec3 index = key * 8 + glm::ivec3(i % 8, (i / 8) % 8, i / 64);
            const glm::dvec3 centre = (glm::dvec3(index) + 0.5) * voxel;
            const double sdf = z_plane - centre.z;
            ASSERT_GE(sdf, -mu - 1e-12) << "fused behind the band";
            EXPECT_NEAR(v.tsdf, std::min(1.0, sdf / mu), 1e-12);
            EXPECT_EQ(v.weight, 1.0);
            ++checked;
        }
    EXPECT_GT(checked, 1000);
}

TEST(TsdfReference, RunningAverageAndWeightCap) {
    const Intrinsics k = small_camera();
    reference::Volume volume{.params = params_at(0.01)};
    volume.params.max_weight = 2.0f;
    const double voxel = volume.params.voxel_size_m, mu = volume.params.truncation();
    const double planes[3] = {0.5037, 0.5137, 0.5137};
    for (double z : planes) reference::integrate(volume, plane_depth(k, z), nullptr, k, glm::dmat4(1.0));
    // A voxel near the optical axis, inside all three bands: average of the first two, then the cap
    // (weight 2) makes the third count as (2·avg + new) / 3.
    const glm::ivec3 index(0, 0, 50);  // centre z = 0.505
    const reference::Voxel* v = volume.voxel(index);
    ASSERT_NE(v, nullptr);
    const double z = (index.z + 0.5) * voxel;
    const double a = (planes[0] - z) / mu, b = (planes[1] - z) / mu;
    const double avg2 = (a + b) / 2;
    EXPECT_NEAR(v->tsdf, (2 * avg2 + b) / 3, 1e-12);
    EXPECT_EQ(v->weight, 2.0);
}

TEST(TsdfReference, BandBlocksAreBracketed) {
    const Intrinsics k = small_camera();
    const glm::dmat4 pose = glm::dmat4(glm::dvec4(1, 0, 0, 0), glm::dvec4(0, 0.96, 0.28, 0), glm::dvec4(0, -0.28, 0.96, 0),
                                       glm::dvec4(0.01, -0.02, 0.03, 1));
    const reference::BandBlocks band =
        reference::band_blocks(sphere_depth(k, {0.02, 0.01, 0.6}, 0.15), k, pose, params_at(0.004));
    ASSERT_FALSE(band.exact.empty());
    for (const auto& b : band.subset) EXPECT_TRUE(band.exact.count(b));
    for (const auto& b : band.exact) EXPECT_TRUE(band.superset.count(b));
    EXPECT_GT(band.subset.size(), band.exact.size() * 9 / 10);
}

TEST(TsdfReference, RaycastFindsThePlane) {
    const Intrinsics k = small_camera();
    const double z_plane = 0.5037;
    reference::Volume volume{.params = params_at(0.01)};
    reference::integrate(volume, plane_depth(k, z_plane), nullptr, k, glm::dmat4(1.0));
    const reference::RaycastImage image = reference::raycast(volume, k, glm::dmat4(1.0));
    int hits = 0, compared = 0;
    for (size_t p = 0; p < image.depth.size(); ++p) {
        if (image.depth[p] > 0) ++hits;
        // (`ambiguous` is about float on the GPU deciding otherwise; here the double result itself is tested.)
        if (image.depth[p] <= 0) continue;
        // Within a few pixels of the border, voxels whose centres project outside were never fused,
        // so cells there are partly unobserved (no normal, the crossing placed off the plane).
        const int x = int(p % size_t(k.width)), y = int(p / size_t(k.width));
        if (x < 8 || y < 8 || x >= k.width - 8 || y >= k.height - 8) continue;
        EXPECT_NEAR(image.depth[p], z_plane, 1e-9) << "pixel " << p % k.width << ", " << p / k.width;  // the trilinear field is linear along z
        EXPECT_NEAR(image.normal[p].z, -1.0, 1e-9);
        ++compared;
    }
    // Rays near the image border leave the fused frustum before the surface may miss; most hit.
    EXPECT_GT(hits, int(image.depth.size()) * 8 / 10);
    EXPECT_GT(compared, (k.width - 16) * (k.height - 16) * 99 / 100);
}

TEST(TsdfReference, RaycastAndMarchingCubesFindTheSphere) {
    const Intrinsics k = small_camera();
    const glm::dvec3 centre(0.0, 0.0, 0.6);
    const double radius = 0.15, voxel = 0.004;
    reference::Volume volume{.params = params_at(voxel)};
    reference::integrate(volume, sphere_depth(k, centre, radius), nullptr, k, glm::dmat4(1.0));
    const reference::RaycastImage image = reference::raycast(volume, k, glm::dmat4(1.0));
    // Where the surface faces the camera (cos ≥ 0.7) the projective distance is close to the
    // Euclidean one; a pixel (~3.5 mm here) of nearest-pixel lookup bounds the error.
    double worst = 0;
    int compared = 0;
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const glm::dvec3 ray = pixel_ray(k, x, y);
            const double t = sphere_hit(ray, centre, radius);
            if (t <= 0) continue;
            const glm::dvec3 n = glm::normalize(t * ray - centre);
            if (-glm::dot(n, ray) < 0.7) continue;
            const double got = image.depth[size_t(y) * k.width + x];
            ASSERT_GT(got, 0) << "no hit at " << x << ", " << y;
            worst = std::max(worst, std::abs(got - t * ray.z));
            ++compared;
        }
    EXPECT_GT(compared, 2000);
    EXPECT_LT(worst, 0.001);

    const mesh::reference::Mesh m = mesh::reference::marching_cubes(volume, 1.0);
    ASSERT_GT(m.triangles.size(), 1000u);
    int facing = 0;
    double worst_vertex = 0;
    for (const auto& [key, p] : m.vertices) {
        const glm::dvec3 n = glm::normalize(p - centre);
        if (-glm::dot(n, glm::normalize(p)) >= 0.7) worst_vertex = std::max(worst_vertex, std::abs(glm::length(p - centre) - radius));
    }
    for (const auto& t : m.triangles) {
        const glm::dvec3 a = m.vertices.at(t[0]), b = m.vertices.at(t[1]), c = m.vertices.at(t[2]);
        const glm::dvec3 mid = (a + b + c) / 3.0;
        if (-glm::dot(glm::normalize(mid - centre), glm::normalize(mid)) < 0.7) continue;
        // Winding points from inside (behind the surface) to outside: toward the camera here.
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), mid - centre), 0.0);
        ++facing;
    }
    EXPECT_GT(facing, 500);
    EXPECT_LT(worst_vertex, 0.001);
}

TEST(MarchingCubesReference, PlaneVerticesLieOnThePlane) {
    const Intrinsics k = small_camera();
    const double z_plane = 0.5037;
    reference::Volume volume{.params = params_at(0.01)};
    reference::integrate(volume, plane_depth(k, z_plane), nullptr, k, glm::dmat4(1.0));
    const mesh::reference::Mesh m = mesh::reference::marching_cubes(volume, 1.0);
    ASSERT_GT(m.triangles.size(), 100u);
    for (const auto& [key, p] : m.vertices) EXPECT_NEAR(p.z, z_plane, 1e-9);
    for (const auto& t : m.triangles) {
        const glm::dvec3 a = m.vertices.at(t[0]), b = m.vertices.at(t[1]), c = m.vertices.at(t[2]);
        EXPECT_LT(glm::cross(b - a, c - a).z, 0.0);  // faces the camera (the outside, tsdf > 0)
    }
}
