// `headon play DIR [--realtime] [--show] [--compare REF] [--json FILE]`: plays a sequence folder (or
// anything the file source reads) through the capture path and prints statistics: frames, rate,
// timestamp jitter, gaps (frames the recording is missing), the queue's drops and pairing. With
// --realtime frames come at their timestamps and a slow consumer loses frames (counted); without
// it they come as fast as they are read, none dropped. --compare REF checks every frame's depth,
// colour and timestamp against another recording's first frames, bit for bit (record → play round
// trips; a reference with fewer frames is a mismatch).
// --show draws the frames in a window (play_window.h; needs a display), q or Esc stops early.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/play_window.h"
#include "engine/capture/frame_queue.h"
#include "engine/io/atomic_file.h"
#include "engine/util/statistics.h"

namespace headon::cli {
int run_play(Args& args) {
    if (args.flag("--help")) {
        std::puts("usage: headon play DIR [--realtime] [--show] [--compare REF] [--json FILE]\n"
                  "  statistics of a recorded sequence: frame rate, timestamp jitter, drops (docs/capture.md)\n"
                  "  --realtime      play at the recorded rate (default: as fast as it reads)\n"
                  "  --show          draw it in a window (needs a display; q or Esc stops early)\n"
                  "  --compare REF   check every frame's depth, colour and timestamp against recording REF, bit for bit\n"
                  "  --json FILE     the statistics as JSON");
        return 0;
    }
    const bool realtime = args.flag("--realtime");
    const bool show = args.flag("--show");
    auto compare = args.value("--compare");
    auto json_path = args.value("--json");
    auto dir = args.positional();
    if (!args.finish("play") || args.failed()) return 2;
    if (!dir) {
        std::fprintf(stderr, "usage: headon play DIR [--realtime] [--show] [--compare REF] [--json FILE]\n");
        return 2;
    }
    auto source = capture::open_source("file:" + *dir + (realtime ? "" : "?pace=fast"));
    if (!source) {
        std::fprintf(stderr, "headon play: %s\n", source.error().reason.c_str());
        return 1;
    }
    std::unique_ptr<capture::CaptureSource> reference;
    std::optional<capture::FrameQueue> reference_queue;
    if (compare) {
        auto r = capture::open_source("file:" + *compare + "?pace=fast");
        if (!r) {
            std::fprintf(stderr, "headon play: --compare: %s\n", r.error().reason.c_str());
            return 1;
        }
        reference = std::move(*r);
        reference_queue.emplace(capture::queue_options_for(reference->info(), 2));
        if (auto ok = reference->start(*reference_queue); !ok) {
            std::fprintf(stderr, "headon play: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    const capture::SourceInfo& info = (*source)->info();
    std::unique_ptr<PlayWindow> window;
    if (show) {
        auto opened = PlayWindow::open("headon play " + *dir, info.depth_unit_m);
        if (!opened) {
            std::fprintf(stderr, "headon play: %s\n", opened.error().reason.c_str());
            return 2;
        }
        window = std::move(*opened);
    }
    capture::FrameQueue queue(capture::queue_options_for(info, 2));
    if (auto ok = (*source)->start(queue); !ok) {
        std::fprintf(stderr, "headon play: %s\n", ok.error().reason.c_str());
        return 1;
    }
    std::vector<int64_t> timestamps;
    std::vector<double> wait_ms;
    uint64_t depth_mismatch = 0, color_mismatch = 0, time_mismatch = 0, compared = 0;
    bool reference_short = false;
    while (auto f = queue.pop(std::chrono::milliseconds(10'000))) {
        timestamps.push_back(f->timestamp_us());
        wait_ms.push_back(double(capture::steady_now_us() - f->arrival_us()) * 1e-3);
        if (window && !window->show(*f)) break;
        if (reference) {
            auto r = reference_queue->pop(std::chrono::milliseconds(10'000));
            if (!r) {
                reference_short = true;
                continue;
            }
            ++compared;
            depth_mismatch += bool(f->depth) != bool(r->depth) || (f->depth && f->depth->depth.pixels != r->depth->depth.pixels);
            color_mismatch += bool(f->color) != bool(r->color) || (f->color && !(f->color->rgb.pixels == r->color->rgb.pixels));
            time_mismatch += f->timestamp_us() != r->timestamp_us();
        }
    }
    if (queue.closed_with_error()) {
        std::fprintf(stderr, "headon play: %s\n", queue.closed_reason().c_str());
        return 1;
    }
    const bool reference_longer = reference && reference_queue->pop(std::chrono::milliseconds(2000)).has_value();
    const capture::FrameQueueStats stats = queue.stats();
    std::vector<double> intervals;
    for (size_t i = 1; i < timestamps.size(); ++i) intervals.push_back(double(timestamps[i] - timestamps[i - 1]));
    const double median_us = median(intervals);
    double mean = 0, var = 0, max_dev = 0;
    uint64_t missing = 0;
    for (double v : intervals) mean += v / double(intervals.size());
    for (double v : intervals) {
        var += (v - mean) * (v - mean) / double(intervals.size());
        max_dev = std::max(max_dev, std::abs(v - median_us));
        if (median_us > 0 && v > 1.5 * median_us) missing += uint64_t(std::llround(v / median_us)) - 1;
    }
    const double duration_s = timestamps.size() > 1 ? double(timestamps.back() - timestamps.front()) * 1e-6 : 0;
    const double rate = duration_s > 0 ? double(timestamps.size() - 1) / duration_s : 0;
    std::printf("%s: %zu frames over %.3f s, %.3f Hz (%s%s%s)\n", dir->c_str(), timestamps.size(), duration_s, rate,
                info.has_color ? "colour" : "", info.has_color && info.has_depth ? " + " : "", info.has_depth ? "depth" : "");
    std::printf("  frame interval: median %.1f us, jitter (std dev) %.1f us, max deviation %.1f us\n", median_us, std::sqrt(var), max_dev);
    std::printf("  gaps: %llu frames missing by the timestamps\n", (unsigned long long)missing);
    std::printf("  playback (%s): delivered %llu, dropped %llu, unpaired %llu, max colour-depth gap %llu us, "
                "wait arrival->consumer median %.2f ms\n",
                realtime ? "real time" : "as fast as possible", (unsigned long long)stats.delivered, (unsigned long long)stats.dropped,
                (unsigned long long)stats.unpaired, (unsigned long long)stats.max_pair_gap_seen_us, median(wait_ms));
    if (window) std::printf("  shown in a window: %llu frames\n", (unsigned long long)window->shown());
    if (reference)
        std::printf("  compared with %s: %llu frames; mismatched depth %llu, colour %llu, timestamps %llu%s\n", compare->c_str(),
                    (unsigned long long)compared, (unsigned long long)depth_mismatch, (unsigned long long)color_mismatch,
                    (unsigned long long)time_mismatch, reference_short ? " (the reference has fewer frames)" : reference_longer ? " (the reference goes on; its first frames were compared)" : "");
    const uint64_t mismatches = depth_mismatch + color_mismatch + time_mismatch + (reference_short ? 1 : 0);
    if (json_path) {
        nlohmann::json j = {{"sequence", *dir}, {"frames", timestamps.size()}, {"duration_s", duration_s}, {"rate_hz", rate},
                            {"interval_median_us", median_us}, {"jitter_us", std::sqrt(var)}, {"max_interval_deviation_us", max_dev},
                            {"missing_frames", missing}, {"dropped", stats.dropped}, {"unpaired", stats.unpaired},
                            {"realtime", realtime}};
        if (reference) {
            j["compared_frames"] = compared;
            j["depth_mismatches"] = depth_mismatch;
            j["color_mismatches"] = color_mismatch;
            j["timestamp_mismatches"] = time_mismatch;
            j["mismatches"] = mismatches;
        }
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon play: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    if (reference && mismatches) {
        std::fprintf(stderr, "headon play: %s differs from %s\n", dir->c_str(), compare->c_str());
        return 1;
    }
    return 0;
}

}  // namespace headon::cli
