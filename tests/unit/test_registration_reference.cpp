// The depth → colour registration reference (compute/depth/registration.h), the oracle of the GPU
// registration's conformance, against closed forms on the CPU: planes under known extrinsics. A
// fronto-parallel plane at depth d seen from a colour camera shifted by t_x along x moves by
// fx·t_x/d pixels; one shifted by t_z along z sees it at d + t_z, scaled about the principal point.
#include <cmath>

#include <gtest/gtest.h>

#include "compute/depth/registration.h"

using namespace headon;
using namespace headon::depth;

namespace {

Intrinsics small_camera() { return {.fx = 100, .fy = 100, .cx = 40, .cy = 30, .width = 80, .height = 60}; }

Registration shifted(const glm::dvec3& translation) {
    Registration r;
    r.depth = r.colour = small_camera();
    r.colour_from_depth[3] = glm::dvec4(translation, 1.0);
    return r;
}

}  // namespace

TEST(RegistrationReference, IdentityLeavesTheDepthMapAsItIs) {
    const Intrinsics k = small_camera();
    Image<double> depth(k.width, k.height, 0.0);
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) depth.at(x, y) = (x + y) % 7 ? 0.5 + 0.01 * x : 0.0;  // holes stay holes
    const Image<double> registered = reference::register_depth(depth, shifted({0, 0, 0}));
    for (size_t i = 0; i < depth.pixels.size(); ++i) EXPECT_DOUBLE_EQ(registered.pixels[i], depth.pixels[i]) << i;
}

TEST(RegistrationReference, SidewaysBaselineShiftsAPlaneByFocalTimesBaselineOverDepth) {
    // fx·t_x = 5.25 px·m: at d = 1 m depth pixel x lands on [x + 5.25, x + 6.25), whose only colour
    // pixel centre is x + 5.5 (column x + 5); columns 0..4 see nothing. Pixel footprints stay a
    // quarter pixel from every centre, so the result does not hang on rounding.
    const Intrinsics k = small_camera();
    const Image<double> plane(k.width, k.height, 1.0);
    const Image<double> registered = reference::register_depth(plane, shifted({5.25 / k.fx, 0, 0}));
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) EXPECT_DOUBLE_EQ(registered.at(x, y), x < 5 ? 0.0 : 1.0) << x << "," << y;
}

TEST(RegistrationReference, NearerSurfaceWinsWhereParallaxOverlapsThem) {
    // Left half at 1 m shifts by 5.25 px (to columns 5 .. W/2 + 4), right half at 2 m by 2.625 px
    // (to columns W/2 + 3 ..): columns W/2 + 3 and W/2 + 4 receive both and keep the nearer, 1 m.
    const Intrinsics k = small_camera();
    Image<double> depth(k.width, k.height, 0.0);
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) depth.at(x, y) = x < k.width / 2 ? 1.0 : 2.0;
    const Image<double> registered = reference::register_depth(depth, shifted({5.25 / k.fx, 0, 0}));
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const double expected = x < 5 ? 0.0 : x < k.width / 2 + 5 ? 1.0 : 2.0;
            EXPECT_DOUBLE_EQ(registered.at(x, y), expected) << x << "," << y;
        }
}

TEST(RegistrationReference, BaselineAlongTheAxisAddsToTheDepthAndShrinksThePlane) {
    // t_z = 0.5 m behind: the plane at 1 m is at 1.5 m for the colour camera, and depth pixel
    // edges at u map to cx + (u − cx)/1.5, so the covered colour columns are those whose centres
    // fall within cx ± cx/1.5 (rows likewise).
    const Intrinsics k = small_camera();
    const Image<double> plane(k.width, k.height, 1.0);
    const Image<double> registered = reference::register_depth(plane, shifted({0, 0, 0.5}));
    for (int y = 0; y < k.height; ++y)
        for (int x = 0; x < k.width; ++x) {
            const bool inside = std::abs(x + 0.5 - k.cx) < k.cx / 1.5 && std::abs(y + 0.5 - k.cy) < k.cy / 1.5;
            EXPECT_DOUBLE_EQ(registered.at(x, y), inside ? 1.5 : 0.0) << x << "," << y;
        }
}

TEST(RegistrationReference, FootprintMarginGrowsAndShrinksCoverage) {
    // A whole-pixel shift (5 px at 1 m): each footprint is exactly colour pixel x + 5, its centre
    // half a pixel from either edge. A 0.6 px margin grows it over the centres of the pixels on each
    // side (one more column in all, column 4), −0.6 px shrinks it past its own centre (nothing
    // covered); the depth values stay those of the plane.
    const Intrinsics k = small_camera();
    const Image<double> plane(k.width, k.height, 1.0);
    const Registration r = shifted({5.0 / k.fx, 0, 0});
    const Image<double> grown = reference::register_depth(plane, r, 0.6);
    const Image<double> exact = reference::register_depth(plane, r, 0.0);
    const Image<double> shrunk = reference::register_depth(plane, r, -0.6);
    int covered_grown = 0, covered_exact = 0, covered_shrunk = 0;
    for (size_t i = 0; i < plane.pixels.size(); ++i) {
        for (const Image<double>* im : {&grown, &exact, &shrunk})
            EXPECT_TRUE(im->pixels[i] == 0.0 || im->pixels[i] == 1.0) << i;
        EXPECT_GE(grown.pixels[i], exact.pixels[i]);
        EXPECT_GE(exact.pixels[i], shrunk.pixels[i]);
        covered_grown += grown.pixels[i] > 0, covered_exact += exact.pixels[i] > 0, covered_shrunk += shrunk.pixels[i] > 0;
    }
    EXPECT_EQ(covered_exact, (k.width - 5) * k.height);
    EXPECT_EQ(covered_grown, (k.width - 4) * k.height);
    EXPECT_EQ(covered_shrunk, 0);
}
