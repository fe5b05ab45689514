// `headon fakenect-dump --from DIR --out DUMP [--frames N]`: real Kinect v1 frames on disk (a
// sequence folder or the 7-Scenes layout) → a recording Debian's fakenect plays back through the
// libfreenect API (format: engine/capture/fakenect_dump.h). Run a libfreenect program on it with
//   FAKENECT_PATH=DUMP LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/fakenect headon record --source kinect:0 ...
#include <cstdio>

#include "apps/headon/commands.h"
#include "engine/capture/fakenect_dump.h"

namespace headon::cli {

int run_fakenect_dump(Args& args) {
    if (args.flag("--help")) {
        std::puts("usage: headon fakenect-dump --from DIR --out DUMP [--frames N]\n"
                  "  Kinect v1 frames (a sequence folder or the 7-Scenes layout) -> a fakenect recording\n"
                  "  --frames N   the first N frames, 0 .. 100000000 (default 0: all)");
        return 0;
    }
    auto from = args.value("--from");
    auto out = args.value("--out");
    const int frames = args.integer("--frames", 0, 0, 100'000'000);  // 0: all
    if (!args.finish("fakenect-dump") || args.failed()) return 2;
    if (!from || !out) {
        std::fprintf(stderr, "usage: headon fakenect-dump --from DIR --out DUMP [--frames N in 0 .. 100000000, 0: all]\n");
        return 2;
    }
    auto stats = capture::write_fakenect_dump(*from, *out, {.max_frames = size_t(frames)});
    if (!stats) {
        std::fprintf(stderr, "headon fakenect-dump: %s\n", stats.error().reason.c_str());
        return 1;
    }
    std::printf("wrote %zu Kinect frames to %s (%zu of %zu valid depth pixels outside the 11-bit model's range became 2047)\n",
                stats->frames, out->c_str(), stats->depth_pixels_out_of_range, stats->depth_pixels);
    return 0;
}

}  // namespace headon::cli
