// The landmark host pass on a real device (lavapipe in CI): the colour uploaded as RGBA words
// reaches the tracker as the same grey image the CPU path makes, inside execute(), and a frame
// graph built again each frame tracks across frames.
#include <cmath>
#include <cstring>

#include "compute/common/gpu_run.h"
#include "compute/landmarks/landmark_pass.h"
#include "engine/util/pixel_packing.h"
#include "gpu_test_context.h"

using namespace headon;
using namespace headon::graph;
using namespace headon::landmarks;
using headon::test::gpu_context;

namespace {

// Finds a "face" centred on the brightest pixel, so what it returns shows what it was shown.
class BrightestPixel final : public LandmarkDetector {
public:
    GreyImage last_seen;
    int searches = 0;
    std::string name() const override { return "brightest pixel"; }
    std::vector<FaceDetection> detect_faces(const GreyImage& image) override {
        ++searches;
        last_seen = image;
        size_t best = 0;
        for (size_t i = 0; i < image.pixels.size(); ++i)
            if (image.pixels[i] > image.pixels[best]) best = i;
        const double x = double(best % size_t(image.width)) + 0.5, y = double(best / size_t(image.width)) + 0.5;
        return {{{x - 10, y - 10, x + 10, y + 10}, 1.0}};
    }
    LandmarkPoints fit(const GreyImage& image, const FaceBox& box) override {
        last_seen = image;
        LandmarkPoints p{};
        for (int i = 0; i < kLandmarkCount; ++i) {
            const double a = 2 * M_PI * i / kLandmarkCount;
            p[size_t(i)] = box.center() + 10.0 * glm::dvec2(std::cos(a), std::sin(a));
        }
        p[kOuterEyeRight] = box.center() + glm::dvec2(-6, -2);
        p[kOuterEyeLeft] = box.center() + glm::dvec2(6, -2);
        return p;
    }
};

}  // namespace

class LandmarkPassGpu : public headon::test::GpuTest {};

TEST_F(LandmarkPassGpu, TheHostPassSeesTheUploadedColourAndTracksAcrossFrames) {
    TransientPool pool(gpu_context());
    BrightestPixel detector;
    LandmarkTracker tracker(detector, {.check_every = 0});
    Image<glm::u8vec3> rgb(64, 48);
    for (int y = 0; y < rgb.height; ++y)
        for (int x = 0; x < rgb.width; ++x) rgb.at(x, y) = glm::u8vec3(x * 3, y * 4, (x + y) % 50);
    rgb.at(40, 20) = glm::u8vec3(255, 255, 255);
    std::vector<uint32_t> words;
    pack_rgba_words(rgb, words);
    for (int frame = 0; frame < 3; ++frame) {
        LandmarkPassOutput out;
        auto ok = gpu_run::run_once(gpu_context(), pool, [&](FrameGraph& g) {
            const BufferHandle color = gpu_run::upload(g, "test.color", words);
            add_landmark_pass(g, color, {.width = 64, .height = 48}, tracker, out);
        });
        ASSERT_TRUE(ok.ok()) << ok.error().reason;
        ASSERT_TRUE(out.face.has_value()) << frame;
        EXPECT_EQ(out.face->source, frame == 0 ? FitSource::detected : FitSource::tracked);
        EXPECT_NEAR(out.face->box.center().x, 40.5, 1e-9);
        EXPECT_NEAR(out.face->box.center().y, 20.5, 1e-9);
        EXPECT_EQ(detector.last_seen.pixels, to_grey(rgb).pixels);
        EXPECT_GT(out.host_ms, 0.0);
    }
    EXPECT_EQ(detector.searches, 1);
}
