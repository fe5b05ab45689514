// The landmark host pass (compute/landmarks/landmark_pass.h) in a compile-only frame graph: a
// transfer into host memory, then a host pass that is live although nothing reads from it.
#include <gtest/gtest.h>

#include "compute/landmarks/landmark_pass.h"
#include "engine/util/pixel_packing.h"

using namespace headon;
using namespace headon::graph;
using namespace headon::landmarks;

namespace {

class NoFaces final : public LandmarkDetector {
public:
    int calls = 0;
    std::string name() const override { return "none"; }
    std::vector<FaceDetection> detect_faces(const GreyImage&) override { return ++calls, std::vector<FaceDetection>{}; }
    LandmarkPoints fit(const GreyImage&, const FaceBox&) override { return ++calls, LandmarkPoints{}; }
};

}  // namespace

TEST(LandmarkPass, ACopyToHostMemoryThenAHostPassThatStaysLive) {
    FrameGraph graph(nullptr, nullptr);
    NoFaces detector;
    LandmarkTracker tracker(detector);
    LandmarkPassOutput out;
    BufferHandle color = graph.import_virtual_buffer("capture.color", 64 * 48 * 4);
    add_landmark_pass(graph, color, {.width = 64, .height = 48}, tracker, out);
    auto ok = graph.compile();
    ASSERT_TRUE(ok.ok()) << ok.error().reason;
    EXPECT_EQ(graph.live_pass_names(), (std::vector<std::string>{"landmarks.color_to_host", "landmarks.fit"}));
    EXPECT_EQ(detector.calls, 0) << "the dry run must not run the tracker";
}

TEST(LandmarkPass, TheHostPassSeesTheSameGreyAsTheCpuPath) {
    Image<glm::u8vec3> rgb(5, 3);
    for (size_t i = 0; i < rgb.pixels.size(); ++i) rgb.pixels[i] = glm::u8vec3(17 * i, 255 - 13 * i, 40 + 9 * i);
    std::vector<uint32_t> words;
    pack_rgba_words(rgb, words);
    const GreyImage from_words = grey_from_rgba_words(words.data(), 5, 3);
    const GreyImage from_rgb = to_grey(rgb);
    EXPECT_EQ(from_words.pixels, from_rgb.pixels);
    EXPECT_EQ(to_grey(Image<glm::u8vec3>(1, 1, {255, 255, 255})).pixels[0], 255);
    EXPECT_EQ(to_grey(Image<glm::u8vec3>(1, 1, {0, 255, 0})).pixels[0], 150);  // 0.587 · 255 = 149.7
}
