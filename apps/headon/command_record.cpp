// `headon record --source SPEC --out DIR [--frames N | --seconds S] [--overwrite] [--json FILE]
//  [--reconnect-attempts N]`: a capture source (engine/capture/source.h) → a sequence folder,
// written atomically. A device that disappears mid-stream ends the recording with a clear message
// and exit status 1, and the frames recorded until then are kept as a valid sequence.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"
#include "engine/capture/recorder.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

int run_record(Args& args) {
    auto spec = args.value("--source");
    auto out = args.value("--out");
    auto frames = args.integer("--frames", 1, 100'000'000);
    auto seconds = args.number("--seconds", NumberRange::above(0, 86'400, "s"));
    auto json_path = args.value("--json");
    const bool overwrite = args.flag("--overwrite");
    const int attempts = args.integer("--reconnect-attempts", 3, 0, 1000);
    if (args.flag("--help")) {
        std::puts("usage: headon record --source SPEC --out DIR [--frames N | --seconds S] [--overwrite] [--json FILE]\n"
                  "                     [--reconnect-attempts N]\n"
                  "  SPEC: v4l2:/dev/videoN[?format=yuyv|mjpeg|nv12|z16&width=W&height=H&fps=F], kinect:N, openni:N,\n"
                  "        file:DIR[?pace=realtime|fast&frames=N&loop=1] (see docs/capture.md)\n"
                  "  --frames N: 1 .. 100000000; --seconds S: above 0, at most 86400 (a day);\n"
                  "  --reconnect-attempts N: 0 .. 1000 (default 3)");
        return 0;
    }
    if (!args.finish("record") || args.failed()) return 2;
    if (!spec || !out) {
        std::fprintf(stderr, "headon record: --source SPEC and --out DIR are required (see --help)\n");
        return 2;
    }
    capture::RecordOptions options;
    options.overwrite = overwrite;
    if (frames && seconds) {
        std::fprintf(stderr, "headon record: give --frames or --seconds, not both\n");
        return 2;
    }
    if (frames) options.frames = uint64_t(*frames);
    if (seconds) options.seconds = *seconds;
    // A spec that does not parse is a bad argument (exit 2, like every refused option); a device
    // that cannot be opened is input the tool cannot use (exit 1).
    if (auto parsed = capture::parse_source_spec(*spec); !parsed) {
        std::fprintf(stderr, "headon record: --source: %s\n", parsed.error().reason.c_str());
        return 2;
    }
    auto source = capture::open_source(*spec, {.reconnect_attempts = attempts, .reconnect_interval_ms = 500});
    if (!source) {
        std::fprintf(stderr, "headon record: %s\n", source.error().reason.c_str());
        return 1;
    }
    const capture::SourceInfo& info = (*source)->info();
    std::fprintf(stderr, "headon record: %s — %s\n", info.sensor.c_str(), info.notes.c_str());
    Progress progress("headon record: frame", size_t(options.frames.value_or(0)));  // 0: not known (--seconds, or to the end)
    options.progress = [&](uint64_t n, const capture::FrameQueueStats& s) {
        progress.update(size_t(n), "(dropped %llu, unpaired %llu)", (unsigned long long)s.dropped,
                        (unsigned long long)s.unpaired);
    };
    auto result = capture::record_sequence(**source, *out, options);
    progress.end_line();
    if (!result) {
        std::fprintf(stderr, "headon record: %s\n", result.error().reason.c_str());
        return 1;
    }
    const double fps = result->seconds > 0 ? double(result->frames) / result->seconds : 0;
    std::printf("recorded %llu frames to %s in %.2f s (%.1f frames/s); dropped %llu (consumer slow), unpaired %llu, "
                "device errors %llu, reconnects %llu\n",
                (unsigned long long)result->frames, out->c_str(), result->seconds, fps, (unsigned long long)result->queue.dropped,
                (unsigned long long)result->queue.unpaired, (unsigned long long)result->source.device_errors,
                (unsigned long long)result->source.reconnects);
    if (json_path) {
        nlohmann::json j = {{"source", info.spec},          {"out", *out},
                            {"frames", result->frames},     {"seconds", result->seconds},
                            {"dropped", result->queue.dropped}, {"unpaired", result->queue.unpaired},
                            {"device_errors", result->source.device_errors}, {"reconnects", result->source.reconnects},
                            {"device_lost", result->device_lost}, {"end_reason", result->end_reason}};
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon record: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    if (result->device_lost) {
        std::fprintf(stderr, "headon record: %s; the %llu frames recorded before are kept in '%s'\n", result->end_reason.c_str(),
                     (unsigned long long)result->frames, out->c_str());
        return 1;
    }
    return 0;
}

}  // namespace headon::cli
