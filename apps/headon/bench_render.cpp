// `headon bench --render --rig RIGDIR --groundtruth SEQDIR [--frames N] [--json FILE]`: the synthesis
// of video-based rendering per pass (median GPU time over the frames, compute/vbr) and, in the same
// run on the same inputs — each frame's cross-projected warp fields and retrieved keyframes, read
// back — the same work by OpenCV: the field extended by a pyrDown/pyrUp push–pull, the keyframes
// warped with remap and blended with the masks over the background, as a ratio. A benchmark, not a
// test: on lavapipe only the ratios mean anything.
#include <chrono>
#include <cstdio>
#include <map>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "compute/common/gpu_run.h"
#include "compute/vbr/field_extension.h"
#include "compute/vbr/render_session.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_io.h"
#include "engine/util/pixel_packing.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Gortler's push–pull with OpenCV's pyramid: premultiplied (w·v, w) reduced by pyrDown (a 5×5
// Gaussian, so 4× its mean weight stands for the 2×2 sum, clamped to 1), filled back up by pyrUp.
cv::Mat opencv_extend(const cv::Mat& field) {
    std::vector<cv::Mat> values{field}, weights;  // per level: v (xyz) and w in [0, 1]
    auto split_weight = [](const cv::Mat& f) {
        std::vector<cv::Mat> c;
        cv::split(f, c);
        return c[3];
    };
    weights.push_back(cv::min(cv::max(split_weight(field), 0.0), 1.0));
    while (values.back().cols > 1 || values.back().rows > 1) {
        std::vector<cv::Mat> c;
        cv::split(values.back(), c);
        cv::Mat w = weights.back();
        for (int k = 0; k < 3; ++k) c[k] = c[k].mul(w);
        c[3] = w;
        cv::Mat premultiplied, down;
        cv::merge(c, premultiplied);
        cv::pyrDown(premultiplied, down, cv::Size((premultiplied.cols + 1) / 2, (premultiplied.rows + 1) / 2));
        cv::split(down, c);
        cv::Mat sum = 4.0 * c[3], safe = cv::max(c[3], 1e-12);
        for (int k = 0; k < 3; ++k) c[k] = c[k] / safe;
        values.push_back(cv::Mat());
        cv::merge(c, values.back());
        weights.push_back(cv::min(sum, 1.0));
    }
    cv::Mat filled = values.back();
    for (int l = int(values.size()) - 2; l >= 0; --l) {
        cv::Mat up;
        cv::pyrUp(filled, up, values[size_t(l)].size());
        cv::Mat w, w4;
        cv::Mat channels[] = {weights[size_t(l)], weights[size_t(l)], weights[size_t(l)], weights[size_t(l)]};
        cv::merge(channels, 4, w4);
        filled = values[size_t(l)].mul(w4) + up.mul(cv::Scalar::all(1.0) - w4);
    }
    return filled;
}

struct PeerTimes {
    double extend_ms = 0, warp_blend_ms = 0;
};

PeerTimes opencv_synthesis(const vbr::RenderedFrame& frame, const std::vector<uint32_t>& background, int width, int height) {
    PeerTimes t;
    const size_t plane = size_t(width) * size_t(height);
    std::vector<cv::Mat> extended;
    auto start = Clock::now();
    for (uint32_t p = 0; p < vbr::part_count; ++p) {
        const cv::Mat field(height, width, CV_32FC4, const_cast<glm::vec4*>(frame.field.data() + p * plane));
        extended.push_back(opencv_extend(field));
    }
    t.extend_ms = ms_since(start);
    start = Clock::now();
    cv::Mat grid_x(height, width, CV_32F), grid_y(height, width, CV_32F);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) grid_x.at<float>(y, x) = float(x), grid_y.at<float>(y, x) = float(y);
    cv::Mat total = cv::Mat::zeros(height, width, CV_32F), colour = cv::Mat::zeros(height, width, CV_32FC3),
            coverage = cv::Mat::zeros(height, width, CV_32F);
    std::vector<cv::Mat> masks;
    for (uint32_t p = 0; p < vbr::part_count; ++p) {
        std::vector<cv::Mat> c;
        cv::split(extended[p], c);
        masks.push_back(cv::max(c[2], 0.0));
        total += masks.back();
    }
    for (uint32_t p = 0; p < vbr::part_count; ++p) {
        std::vector<cv::Mat> c;
        cv::split(extended[p], c);
        const cv::Mat keyframe(height, width, CV_8UC4, const_cast<uint32_t*>(frame.keyframe_words[p].data()));
        cv::Mat warped, warped_f;
        cv::remap(keyframe, warped, grid_x + c[0], grid_y + c[1], cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        warped.convertTo(warped_f, CV_32FC4, 1.0 / 255.0);
        std::vector<cv::Mat> rgba;
        cv::split(warped_f, rgba);
        const cv::Mat weight = masks[p].mul(rgba[3]) / cv::max(total, 1e-6);
        cv::Mat rgb, weight3;
        cv::merge(std::vector<cv::Mat>{rgba[0], rgba[1], rgba[2]}, rgb);
        cv::merge(std::vector<cv::Mat>{weight, weight, weight}, weight3);
        colour += rgb.mul(weight3);
        coverage += weight;
    }
    const cv::Mat plate(height, width, CV_8UC4, const_cast<uint32_t*>(background.data()));
    cv::Mat plate_f, plate_rgb, rest3, out;
    plate.convertTo(plate_f, CV_32FC4, 1.0 / 255.0);
    cv::cvtColor(plate_f, plate_rgb, cv::COLOR_RGBA2RGB);
    const cv::Mat rest = 1.0 - coverage;
    cv::merge(std::vector<cv::Mat>{rest, rest, rest}, rest3);
    colour += plate_rgb.mul(rest3);
    colour.convertTo(out, CV_8UC3, 255.0);
    t.warp_blend_ms = ms_since(start);
    return t;
}

// The synthesis passes alone on the frame's own inputs, timed by the wall clock around execute():
// the same uploads and readback with nothing between them, then with the extension, then with the
// extension and the composite, so that the differences are the passes' times. Per-pass timestamps
// are not used for these: in the renderer's graph on lavapipe (Mesa 22.3) the extension's and the
// composite's passes read ~0.02 ms each while execute() takes ~150 ms longer with them than
// without (measured; gpu.FieldExtension's timing test, a graph of the extension alone, reads
// plausible per-pass times; likely, not verified: llvmpipe bins timestamp queries into its
// rasteriser's scene once a framebuffer has been bound, so they read a later flush's time).
struct SynthesisTimes {
    double extend_ms = 0, composite_ms = 0;
};

Result<SynthesisTimes> synthesis_alone(gpu::Context& gpu, graph::TransientPool& pool, const vbr::RenderedFrame& frame,
                                       const std::vector<uint32_t>& background, vbr::ImageSize size) {
    std::array<double, 3> wall{};
    for (int stages = 0; stages < 3; ++stages) {
        std::vector<glm::vec4> field_out;
        std::vector<uint32_t> image_out;
        graph::FrameGraph graph(&gpu, &pool);
        graph::BufferHandle field = gpu_run::upload(graph, "bench.field", frame.field);
        std::array<graph::BufferHandle, vbr::part_count> keyframes;
        for (uint32_t p = 0; p < vbr::part_count; ++p)
            keyframes[p] = gpu_run::upload(graph, "bench.keyframe" + std::to_string(p), frame.keyframe_words[p]);
        const graph::BufferHandle plate = gpu_run::upload(graph, "bench.background", background);
        if (stages >= 1) field = vbr::add_field_extension(graph, field, {size.width, size.height, vbr::part_count}, "vbr.extend");
        gpu_run::read_into(graph, "bench.field.readback", field, field_out);
        if (stages == 2) gpu_run::read_into(graph, "bench.frame", vbr::add_composite(graph, field, keyframes, plate, size), image_out);
        else
            for (uint32_t p = 0; p < vbr::part_count; ++p) gpu_run::read_into(graph, "bench.keyframe.readback" + std::to_string(p), keyframes[p], image_out);
        if (auto ok = graph.compile(); !ok) return ok.error();
        const auto start = Clock::now();
        if (auto ok = graph.execute(); !ok) return ok.error();
        wall[size_t(stages)] = ms_since(start);
    }
    return SynthesisTimes{wall[1] - wall[0], wall[2] - wall[1]};
}

}  // namespace

int run_bench_render(Args& args) {
    auto rig_dir = args.value("--rig");
    auto groundtruth = args.value("--groundtruth");
    auto json_path = args.value("--json");
    const int frame_count = args.integer("--frames", 12, 3, 100'000);
    auto gpu = open_gpu(args, "bench");
    if (!args.finish("bench")) return 2;
    if (!rig_dir || !groundtruth) {
        std::fprintf(stderr, "headon bench --render: --rig RIGDIR and --groundtruth SEQDIR are required\n");
        return 2;
    }
    if (!gpu) return 1;
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon bench --render: %s\n", reason.c_str());
        return 1;
    };
    auto rig = io::open_rig_bundle(*rig_dir);
    if (!rig) return fail(rig.error().reason);
    auto sequence = io::open_sequence(*groundtruth);
    if (!sequence) return fail(sequence.error().reason);
    auto params = vbr::rig_params_from_groundtruth(*rig, *sequence);
    if (!params) return fail(params.error().reason);
    if (params->size() < size_t(frame_count)) return fail(*groundtruth + " has fewer than --frames frames");
    auto renderer = vbr::Renderer::create(*gpu, *rig);
    if (!renderer) return fail(renderer.error().reason);
    auto plate = io::read_color(rig->background);
    if (!plate) return fail(plate.error().reason);
    std::vector<uint32_t> background;
    pack_rgba_words(*plate, background);

    graph::TransientPool pool(*gpu);
    std::map<std::string, std::vector<double>> pass_ms;
    std::vector<std::string> order;
    std::vector<double> ours_synthesis, ours_extend, ours_composite, ours_total, peer_extend, peer_warp;
    for (int i = 0; i < frame_count; ++i) {
        auto frame = (*renderer)->render(pool, (*params)[size_t(i)].pose, vbr::RenderMode::video, true);
        if (!frame) return fail(frame.error().reason);
        if (i == 0) continue;  // the first frame uploads the rig and warms the caches
        for (const auto& p : frame->profile.passes) {
            if (!pass_ms.count(p.name)) order.push_back(p.name);
            pass_ms[p.name].push_back(p.ms);
        }
        ours_total.push_back(frame->profile.total_ms());
        auto alone = synthesis_alone(*gpu, pool, *frame, background, {uint32_t(rig->colour.width), uint32_t(rig->colour.height)});
        if (!alone) return fail(alone.error().reason);
        ours_extend.push_back(alone->extend_ms);
        ours_composite.push_back(alone->composite_ms);
        ours_synthesis.push_back(alone->extend_ms + alone->composite_ms);
        const PeerTimes peer = opencv_synthesis(*frame, background, rig->colour.width, rig->colour.height);
        peer_extend.push_back(peer.extend_ms);
        peer_warp.push_back(peer.warp_blend_ms);
    }
    std::printf("video-based rendering at %d×%d, %d frames timed (median ms per frame; lavapipe: ratios only)\n"
                "per-pass timestamps of the whole frame's graph (on lavapipe their split after raster.mesh is not reliable):\n",
                rig->colour.width, rig->colour.height, frame_count - 1);
    nlohmann::json passes = nlohmann::json::object();
    for (const std::string& name : order) {
        const double ms = median(pass_ms[name]);
        passes[name] = ms;
        std::printf("  %-28s %8.2f\n", name.c_str(), ms);
    }
    const double ours = median(ours_synthesis), peer = median(peer_extend) + median(peer_warp);
    std::printf("  %-28s %8.2f\n", "total (GPU)", median(ours_total));
    std::printf("synthesis alone, wall clock around execute(): extension %.2f ms, composite %.2f ms\n", median(ours_extend),
                median(ours_composite));
    std::printf("synthesis (extension + composite): ours %.2f ms, OpenCV %.2f ms (pyrDown/pyrUp push-pull %.2f, remap + blend %.2f, "
                "%d threads): ours / OpenCV = %.2f\n",
                ours, peer, median(peer_extend), median(peer_warp), cv::getNumThreads(), ours / peer);
    if (json_path) {
        const nlohmann::json json = {{"frames_timed", frame_count - 1}, {"passes_ms", passes}, {"total_ms", median(ours_total)},
                                     {"synthesis_ms", ours}, {"extend_ms", median(ours_extend)}, {"composite_ms", median(ours_composite)}, {"opencv_ms", peer}, {"opencv_extend_ms", median(peer_extend)},
                                     {"opencv_warp_blend_ms", median(peer_warp)}, {"opencv_threads", cv::getNumThreads()},
                                     {"ratio", ours / peer}, {"device", gpu->info().name}};
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    }
    return 0;
}

}  // namespace headon::cli
