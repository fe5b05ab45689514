#include "compute/depth/depth_background.h"

#include <cmath>
#include <string>

#include "engine/io/rgbd_source.h"
#include "engine/util/quoted.h"

namespace headon::depth {

Result<Image<uint16_t>> load_depth_background(const std::filesystem::path& dir, const Intrinsics& camera) {
    auto source = io::open_rgbd_source(dir);
    if (!source) return source.error();
    if ((*source)->frame_ids().empty()) return make_error("background " + quoted(dir) + ": no frames");
    auto frame = (*source)->load((*source)->frame_ids().front(), false);
    if (!frame) return frame.error();
    if (frame->depth_mm.width != camera.width || frame->depth_mm.height != camera.height)
        return make_error("background " + quoted(dir) + " has " + std::to_string(frame->depth_mm.width) + "×" +
                          std::to_string(frame->depth_mm.height) + " depth, the camera " + std::to_string(camera.width) +
                          "×" + std::to_string(camera.height));
    return std::move(frame->depth_mm);
}

Result<size_t> remove_depth_background(Image<uint16_t>& depth_mm, const Image<uint16_t>& background_mm, double margin_m) {
    if (depth_mm.width != background_mm.width || depth_mm.height != background_mm.height)
        return make_error("background subtraction: the frame is " + std::to_string(depth_mm.width) + "×" +
                          std::to_string(depth_mm.height) + ", the background " + std::to_string(background_mm.width) +
                          "×" + std::to_string(background_mm.height));
    if (!std::isfinite(margin_m) || margin_m < 0)
        return make_error("background subtraction: the margin must be a finite number of metres ≥ 0");
    const long margin_mm = std::lround(margin_m * 1000.0);
    size_t removed = 0;
    for (size_t p = 0; p < depth_mm.pixels.size(); ++p) {
        const long background = background_mm.pixels[p];
        if (background != 0 && depth_mm.pixels[p] != 0 && long(depth_mm.pixels[p]) >= background - margin_mm) {
            depth_mm.pixels[p] = 0;
            ++removed;
        }
    }
    return removed;
}

}  // namespace headon::depth
