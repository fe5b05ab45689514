#include "compute/landmarks/landmark_pass.h"

#include <chrono>

#include "engine/util/pixel_packing.h"

namespace headon::landmarks {
namespace {

using namespace graph;

struct ToHost {
    BufferHandle src_buffer;
    ImageHandle src_image;
    BufferHandle dst;
};

void add_fit(FrameGraph& graph, BufferHandle host_words, const LandmarkPassParams& params, LandmarkTracker& tracker,
             LandmarkPassOutput& out) {
    struct Host {
        BufferHandle words;
    };
    graph.add_pass<Host>(
        params.name + ".fit", PassKind::host,
        [&](PassBuilder& b, Host& d) { d.words = b.read(host_words, Access::host_read); },
        [&tracker, &out, w = int(params.width), h = int(params.height)](const Host& d, PassContext& ctx) {
            const std::byte* words = ctx.host_pointer(d.words);
            if (ctx.dry_run()) return;
            const auto start = std::chrono::steady_clock::now();
            out.face = tracker.next(grey_from_rgba_words(reinterpret_cast<const uint32_t*>(words), w, h));
            out.host_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        });
}

gpu::BufferDesc host_copy_desc(const LandmarkPassParams& params) {
    return {.size = VkDeviceSize(params.width) * params.height * 4, .memory = gpu::MemoryUsage::readback,
            .name = params.name + ".color_host"};
}

}  // namespace

GreyImage grey_from_rgba_words(const uint32_t* words, int width, int height) {
    GreyImage grey(width, height);
    for (size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = luma(unpack_rgb(words[i]));
    return grey;
}

void add_landmark_pass(FrameGraph& graph, BufferHandle color_rgba, const LandmarkPassParams& params,
                       LandmarkTracker& tracker, LandmarkPassOutput& out) {
    const VkDeviceSize bytes = VkDeviceSize(params.width) * params.height * 4;
    const ToHost& copy = graph.add_pass<ToHost>(
        params.name + ".color_to_host", PassKind::transfer,
        [&](PassBuilder& b, ToHost& d) {
            d.src_buffer = b.read(color_rgba, Access::transfer_read);
            d.dst = b.write(b.create_buffer(host_copy_desc(params)), Access::transfer_write);
        },
        [bytes](const ToHost& d, PassContext& ctx) { ctx.copy_buffer(d.src_buffer, d.dst, bytes); });
    add_fit(graph, copy.dst, params, tracker, out);
}

void add_landmark_pass(FrameGraph& graph, ImageHandle color, const LandmarkPassParams& params,
                       LandmarkTracker& tracker, LandmarkPassOutput& out) {
    const ToHost& copy = graph.add_pass<ToHost>(
        params.name + ".color_to_host", PassKind::transfer,
        [&](PassBuilder& b, ToHost& d) {
            d.src_image = b.read(color, Access::transfer_read);
            d.dst = b.write(b.create_buffer(host_copy_desc(params)), Access::transfer_write);
        },
        [](const ToHost& d, PassContext& ctx) { ctx.copy_image_to_buffer(d.src_image, d.dst); });
    add_fit(graph, copy.dst, params, tracker, out);
}

}  // namespace headon::landmarks
