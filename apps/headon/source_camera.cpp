#include "apps/headon/source_camera.h"

#include <cmath>

namespace headon::cli {

Intrinsics assumed_webcam(int width, int height) {
    const double f = 0.5 * double(width) / std::tan(30.0 * M_PI / 180.0);
    return {.fx = f, .fy = f, .cx = 0.5 * width, .cy = 0.5 * height, .width = width, .height = height};
}

Result<SourceCamera> choose_source_camera(const io::SequenceInfo& info, bool rgb_only_asked, const std::string& name) {
    if (!info.color) return make_error(name + " has no colour frames");
    SourceCamera out;
    const bool has_depth = info.depth && info.depth->calibration;
    out.rgb_only = rgb_only_asked || !has_depth;
    if (out.rgb_only) {
        if (info.color->calibration) {
            out.camera = info.color->calibration->pinhole;
        } else {
            out.camera = assumed_webcam(info.color->width, info.color->height);
            out.assumed_intrinsics = true;
        }
        return out;
    }
    out.camera = info.depth->calibration->pinhole;
    const bool registered = info.color->calibration && info.color->calibration->pinhole.width == out.camera.width &&
                            info.color->calibration->pinhole.height == out.camera.height && info.depth_to_color &&
                            *info.depth_to_color == glm::dmat4(1.0);
    if (!registered) return make_error(name + ": colour and depth are not one camera (registering them first is not built yet)");
    return out;
}

}  // namespace headon::cli
