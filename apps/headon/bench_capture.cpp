// `headon bench --capture [--sequence DIR] [--frames N] [--queue N] [--json FILE]`: capture-to-GPU
// latency. A file source plays DIR (default: the 7-Scenes Kinect frames, 640×480 RGB-D) in real
// time by its timestamps (30 Hz); the consumer pops each frame from the latest-frame queue, adds
// the upload pass (engine/capture/frame_upload.h) to a frame graph and executes it. Latency runs
// from the frame's arrival (when it came due, before decoding — as a camera's frame arrives before
// its MJPEG decode) to the upload's fence signalled. Reported: median, p99 and max, the part of it
// spent decoding, waiting in the queue and uploading, the upload passes' GPU time, and the drops.
// No peer library does capture → Vulkan upload, so this benchmark has no peer ratio.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"
#include "apps/headon/gpu_setup.h"
#include "engine/capture/frame_upload.h"
#include "engine/io/atomic_file.h"
#include "engine/util/statistics.h"

namespace headon::cli {
int run_bench_capture(Args& args) {
    auto json_path = args.value("--json");
    const std::string dir = args.value("--sequence").value_or(std::string(HEADON_SHARED_DIR) + "/data/rgbd/7scenes_redkitchen");
    const int frames = args.integer("--frames", 300, 20, 100'000);  // p99 needs a few tens of samples
    const int capacity = args.integer("--queue", 2, 1, 64);
    auto gpu = open_gpu(args, "bench --capture");
    if (!args.finish("bench --capture") || args.failed()) return 2;
    if (!gpu) return 1;
    // loop=1: a 100-frame folder plays on with increasing timestamps, as a camera would.
    auto source = capture::open_source("file:" + dir + "?pace=realtime&loop=1");
    if (!source) {
        std::fprintf(stderr, "headon bench --capture: %s\n", source.error().reason.c_str());
        return 1;
    }
    const capture::SourceInfo& info = (*source)->info();
    auto uploader = capture::FrameUploader::create(gpu.get(), info);
    if (!uploader) {
        std::fprintf(stderr, "headon bench --capture: %s\n", uploader.error().reason.c_str());
        return 1;
    }
    graph::TransientPool pool(*gpu);
    capture::FrameQueue queue(capture::queue_options_for(info, size_t(capacity)));
    std::fprintf(stderr, "headon bench --capture: %d frames of %s (%dx%d colour, %dx%d depth) at %.1f Hz on %s\n", frames,
                 dir.c_str(), info.color_width, info.color_height, info.depth_width, info.depth_height, info.nominal_fps,
                 gpu->info().name.c_str());
    if (auto ok = (*source)->start(queue); !ok) {
        std::fprintf(stderr, "headon bench --capture: %s\n", ok.error().reason.c_str());
        return 1;
    }
    std::vector<double> total, decode, wait, upload, gpu_ms;
    int warmup = 5;
    Progress progress("headon bench --capture: frame", size_t(frames));
    while (int(total.size()) < frames) {
        auto f = queue.pop(std::chrono::milliseconds(5000));
        if (!f) {
            progress.end_line();
            std::fprintf(stderr, "headon bench --capture: the source stopped: %s\n", queue.closed_reason().c_str());
            return 1;
        }
        const int64_t popped = capture::steady_now_us();
        graph::FrameGraph g(gpu.get(), &pool);
        auto up = uploader->add_upload(g, *f);
        if (!up) {
            std::fprintf(stderr, "headon bench --capture: %s\n", up.error().reason.c_str());
            return 1;
        }
        if (auto ok = g.compile(); !ok) return std::fprintf(stderr, "headon bench --capture: %s\n", ok.error().reason.c_str()), 1;
        if (auto ok = g.execute(); !ok) return std::fprintf(stderr, "headon bench --capture: %s\n", ok.error().reason.c_str()), 1;
        const int64_t done = capture::steady_now_us();
        if (warmup > 0) {  // first frames: pipeline caches, staging buffers
            --warmup;
            continue;
        }
        total.push_back(double(done - f->arrival_us()) * 1e-3);
        decode.push_back(double(f->queued_us - f->arrival_us()) * 1e-3);
        wait.push_back(double(popped - f->queued_us) * 1e-3);
        upload.push_back(double(done - popped) * 1e-3);
        gpu_ms.push_back(g.profile().stage_ms("capture.upload"));
        progress.update(total.size());
    }
    (*source)->stop();
    const capture::FrameQueueStats stats = queue.stats();
    std::printf("\ncapture → GPU latency, %zu frames of 640x480 RGB-D at 30 Hz from %s (ms)\n", total.size(), dir.c_str());
    std::printf("  %-44s %8s %8s %8s\n", "", "median", "p99", "max");
    auto row = [](const char* name, const std::vector<double>& v) {
        std::printf("  %-44s %8.2f %8.2f %8.2f\n", name, median(v), quantile(v, 0.99), quantile(v, 1.0));
    };
    row("arrival → upload done (total)", total);
    row("  arrival → queued (read + decode + pairing)", decode);
    row("  queued → taken by the consumer", wait);
    row("  taken → upload done (pack, graph, GPU copy)", upload);
    row("  GPU time of capture.upload.* (timestamps)", gpu_ms);
    std::printf("  frames delivered %llu, dropped %llu (consumer slow), unpaired %llu\n", (unsigned long long)stats.delivered,
                (unsigned long long)stats.dropped, (unsigned long long)stats.unpaired);
    if (json_path) {
        nlohmann::json j = {{"device", gpu->info().name}, {"sequence", dir}, {"frames", total.size()},
                            {"latency_median_ms", median(total)}, {"latency_p99_ms", quantile(total, 0.99)},
                            {"latency_max_ms", quantile(total, 1.0)}, {"decode_median_ms", median(decode)},
                            {"queue_wait_median_ms", median(wait)}, {"upload_median_ms", median(upload)},
                            {"upload_gpu_median_ms", median(gpu_ms)}, {"dropped", stats.dropped}, {"unpaired", stats.unpaired},
                            {"delivered", stats.delivered}};
        if (auto ok = io::write_file_atomic(*json_path, j.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon bench --capture: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace headon::cli
