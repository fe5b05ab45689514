#include "engine/capture/fakenect_dump.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "engine/capture/kinect_depth.h"
#include "engine/io/atomic_file.h"
#include "engine/io/rgbd_source.h"

namespace headon::capture {

Result<FakenectDumpStats> write_fakenect_dump(const std::filesystem::path& source_dir, const std::filesystem::path& out,
                                              const FakenectDumpOptions& options) {
    auto source = io::open_rgbd_source(source_dir);
    if (!source) return source.error();
    std::error_code ec;
    if (std::filesystem::exists(out, ec) && !(std::filesystem::is_directory(out, ec) && std::filesystem::is_empty(out, ec)))
        return make_error("fakenect dump '" + out.string() + "' exists and is not an empty folder");
    std::filesystem::create_directories(out, ec);
    if (ec) return make_error("cannot create '" + out.string() + "': " + ec.message());

    FakenectDumpStats stats;
    std::string index;
    const auto& ids = (*source)->frame_ids();
    const size_t count = options.max_frames ? std::min(options.max_frames, ids.size()) : ids.size();
    for (size_t n = 0; n < count; ++n) {
        auto frame = (*source)->load(ids[n], true);
        if (!frame) return frame.error();
        const std::string where = (*source)->frame_location(ids[n]);
        if (frame->depth_mm.width != 640 || frame->depth_mm.height != 480 || frame->color.width != 640 || frame->color.height != 480)
            return make_error("'" + where + "': a Kinect v1 dump needs 640x480 colour and depth");
        const double t = frame->timestamp_s;
        const auto device_ts = uint32_t(uint64_t(std::llround(t * 1e6)) & 0xffffffffu);
        char name[96];

        std::string depth = "P5 640 480 65535\n";
        const size_t header = depth.size();
        depth.resize(header + 640 * 480 * 2);
        for (size_t i = 0; i < frame->depth_mm.pixels.size(); ++i) {
            const uint16_t mm = frame->depth_mm.pixels[i];
            const uint16_t raw = kinect_mm_to_raw(mm);
            stats.depth_pixels += mm != 0;
            stats.depth_pixels_out_of_range += mm != 0 && raw == kKinectRawInvalid;
            std::memcpy(&depth[header + 2 * i], &raw, 2);
        }
        std::snprintf(name, sizeof(name), "d-%.6f-%u-%06zu.pgm", 1.0 + t, device_ts, n);
        if (auto ok = io::write_file_atomic(out / name, depth); !ok) return ok.error();
        index += std::string(name) + "\n";

        std::string rgb = "P6 640 480 255\n";
        rgb.append(reinterpret_cast<const char*>(frame->color.pixels.data()), frame->color.size_bytes());
        std::snprintf(name, sizeof(name), "r-%.6f-%u-%06zu.ppm", 1.0 + t, device_ts, n);
        if (auto ok = io::write_file_atomic(out / name, rgb); !ok) return ok.error();
        index += std::string(name) + "\n";
        ++stats.frames;
    }
    if (auto ok = io::write_file_atomic(out / "INDEX.txt", index); !ok) return ok.error();
    return stats;
}

}  // namespace headon::capture
