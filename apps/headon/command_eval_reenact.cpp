// `headon eval reenact --rig RIGDIR --source SEQDIR [--groundtruth SEQDIR] [--json FILE]
//  [--side-by-side PNG]`: the reenactment measured (issue 12 item 5).
//   self-reenactment (--groundtruth: the frames the output should equal, the rig's own actor
//   performing): the target placed on the source (reference "source", paper Fig. 12) and the output
//   compared with those frames over the portrait region, as `eval render` does: l2_mean, PSNR, SSIM.
//   cross-reenactment (always, from the source's ground truth): the output re-tracked — its colour,
//   the deformed proxy's depth, dlib's landmarks on it — and the re-tracked expression and head
//   rotation since the first frame compared with the driver's truth: expr_mae, head_rot_median_deg.
#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/gpu_setup.h"
#include "apps/headon/picture_file.h"
#include "apps/headon/progress.h"
#include "apps/headon/reenact_session.h"
#include "compute/body/pose_fit.h"
#include "compute/vbr/render_metrics.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_io.h"
#include "engine/io/image_mat.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::cli {

namespace fs = std::filesystem;

namespace {

void print_help() {
    std::puts(
        "usage: headon eval reenact --rig RIGDIR --source SEQDIR [--groundtruth SEQDIR] [options]\n"
        "  the source (a synthetic sequence with ground truth) reenacted onto the rig, then measured:\n"
        "  --groundtruth SEQDIR  self-reenactment: the frames the output should equal (the rig's own actor's\n"
        "                        performance, usually the source itself); the target is placed on the source\n"
        "                        and l2_mean / psnr_db / ssim are taken over the portrait region\n"
        "  always: the output re-tracked against the source's truth: expr_mae (53 weights),\n"
        "          head_rot_median_deg (head rotation since the first tracked frame)\n"
        "  --json FILE           the figures and per frame; --side-by-side PNG  source | output | truth\n"
        "  and reenact's --frames, --smooth, --landmarks, --face-model, --no-* options");
}

int fail(const std::string& reason) {
    std::fprintf(stderr, "headon eval reenact: %s\n", reason.c_str());
    return 1;
}

double rotation_angle_deg(const glm::dmat3& r) { return glm::degrees(glm::length(body::rotation_vector(r))); }

cv::Mat to_bgr(const cv::Mat& rgb, int height) {
    cv::Mat scaled, bgr;
    cv::resize(rgb, scaled, {int(std::lround(double(rgb.cols) * height / rgb.rows)), height});
    cv::cvtColor(scaled, bgr, cv::COLOR_RGB2BGR);
    return bgr;
}

}  // namespace

int run_eval_reenact(Args& args) {
    if (args.flag("--help")) {
        print_help();
        return 0;
    }
    ReenactOptions options;
    if (int bad = read_reenact_options(args, "eval reenact", options)) return bad;
    auto groundtruth_dir = args.value("--groundtruth");
    auto json_path = args.value("--json");
    auto picture_path = args.value("--side-by-side");
    auto gpu = open_gpu(args, "eval reenact");
    if (!args.finish("eval reenact")) return 2;
    if (!options.rig_dir || !options.source_dir) {
        std::fprintf(stderr, "headon eval reenact: --rig RIGDIR and --source SEQDIR are required\n");
        print_help();
        return 2;
    }
    if (!gpu) return 1;
    if (groundtruth_dir) options.params.reference = reenact::TransferReference::source_aligned;
    options.params.output_depth = true;
    auto session = ReenactSession::open(*gpu, options, "eval reenact");
    if (!session) return fail(session.error().reason);
    const io::RigBundle& rig = *session->rig;
    if (!session->source) return fail("--source must be a synthetic sequence with ground truth, not a video");
    auto truth = facetrack::read_face_truth(*session->source, session->model->expression_count);
    if (!truth) return fail(truth.error().reason);
    std::optional<io::Sequence> compare_to;
    if (groundtruth_dir) {
        auto opened = io::open_sequence(*groundtruth_dir);
        if (!opened) return fail(opened.error().reason);
        if (!opened->info.color || opened->info.color->width != rig.colour.width || opened->info.color->height != rig.colour.height)
            return fail(quoted(fs::path(*groundtruth_dir)) + ": its colour stream is not the size of the rig's colour camera");
        if (opened->frames.size() < session->frame_count)
            return fail(quoted(fs::path(*groundtruth_dir)) + " has fewer frames than the source");
        compare_to = std::move(*opened);
    }
    // The output as an RGB-D sensor in the rig's colour camera would see it, tracked afresh.
    facetrack::SourceTrackerParams retrack_params;
    auto retracker = facetrack::SourceTracker::create(*gpu, *session->model, *session->model_gpu, rig.colour, retrack_params);
    if (!retracker) return fail(retracker.error().reason);
    auto detector = landmarks::make_dlib_detector();
    if (!detector) return fail(detector.error().reason);
    landmarks::LandmarkTracker output_landmarks(**detector);

    struct FrameResult {
        size_t frame = 0;
        bool source_tracked = false, output_tracked = false;
        glm::dmat4 output_head{1.0};
        std::vector<double> output_expression;
        std::optional<vbr::ImageErrors> image;
        double ms = 0;
    };
    std::vector<FrameResult> results;
    std::vector<std::array<cv::Mat, 3>> tiles;  // per frame: source, output, truth (kept small: 3 frames)
    const std::array<size_t, 3> picture_frames{session->frame_count / 4, session->frame_count / 2, (3 * session->frame_count) / 4};
    Progress progress("headon eval reenact: frame", session->frame_count);
    std::deque<Image<glm::u8vec3>> held;
    auto measure = [&](reenact::ReenactedFrame& done) -> Result<void> {
        FrameResult r;
        r.frame = done.source_frame;
        r.source_tracked = done.face_tracked;
        r.ms = done.times.total_ms();
        std::optional<landmarks::LandmarkPoints> points;
        if (auto face = output_landmarks.next(landmarks::to_grey(done.colour))) points = face->points;
        auto retracked = (*retracker)->track(done.colour, done.depth_mm, points);
        if (!retracked) return retracked.error();
        r.output_tracked = retracked->face.tracked;
        r.output_head = retracked->face.model_to_camera;
        r.output_expression = retracked->face.expression;
        cv::Mat truth_mat;
        if (compare_to) {
            const io::FrameGroundTruth& gt = io::frame_groundtruth(*compare_to, r.frame);
            const std::string mask_file = gt.extra.value("masks", nlohmann::json::object()).value("foreground", "");
            if (mask_file.empty()) return make_error(quoted(compare_to->dir) + ": frame " + std::to_string(r.frame) + " has no foreground mask");
            auto mask = io::read_grey_png(compare_to->dir / mask_file);
            if (!mask) return mask.error();
            auto colour = io::read_color(compare_to->dir / compare_to->frames[r.frame].color_file);
            if (!colour) return colour.error();
            truth_mat = io::mat_view(*colour).clone();
            r.image = vbr::compare_images(truth_mat, io::mat_view(done.colour), vbr::portrait_region(io::mat_view(*mask)));
        }
        if (picture_path && tiles.size() < picture_frames.size() &&
            std::find(picture_frames.begin(), picture_frames.end(), r.frame) != picture_frames.end())
            tiles.push_back({to_bgr(io::mat_view(held.front()), rig.colour.height), to_bgr(io::mat_view(done.colour), rig.colour.height),
                             truth_mat.empty() ? cv::Mat() : to_bgr(truth_mat, rig.colour.height)});
        results.push_back(std::move(r));
        progress.update(results.size(), "source %s, output %s%s", results.back().source_tracked ? "tracked" : "lost",
                        results.back().output_tracked ? "re-tracked" : "lost",
                        results.back().image ? (" l2 " + std::to_string(results.back().image->l2_mean)).c_str() : "");
        return {};
    };
    for (size_t f = 0; f < session->frame_count; ++f) {
        auto input = session->read(f);
        if (!input) return fail(input.error().reason);
        held.push_back(input->colour);
        auto done = session->reenactor->next(f, input->colour, input->depth_mm, input->landmarks);
        if (!done) return fail(done.error().reason);
        if (!*done) continue;
        if (auto ok = measure(**done); !ok) return fail(ok.error().reason);
        held.pop_front();
    }
    auto last = session->reenactor->finish();
    if (!last) return fail(last.error().reason);
    if (*last)
        if (auto ok = measure(**last); !ok) return fail(ok.error().reason);
    progress.end_line();
    if (gpu->validation_message_count()) return fail(std::to_string(gpu->validation_message_count()) + " validation message(s)");

    // Cross-reenactment: the output's re-tracked head rotation since the first frame where both the
    // output and the truth are known, against the driver's true rotation since that frame.
    std::vector<double> rotation_errors, expression_errors;
    std::optional<size_t> first;
    nlohmann::json per_frame = nlohmann::json::array();
    for (size_t i = 0; i < results.size(); ++i) {
        const FrameResult& r = results[i];
        nlohmann::json line = {{"frame", r.frame}, {"source_tracked", r.source_tracked}, {"output_tracked", r.output_tracked}};
        if (r.output_tracked) {
            const facetrack::FaceTruth& t = (*truth)[r.frame];
            if (!first) first = i;
            const glm::dmat3 out_delta = glm::dmat3(r.output_head) * glm::transpose(glm::dmat3(results[*first].output_head));
            const glm::dmat3 true_delta = glm::dmat3(t.head_to_camera) * glm::transpose(glm::dmat3((*truth)[results[*first].frame].head_to_camera));
            const double rot = rotation_angle_deg(out_delta * glm::transpose(true_delta));
            double mae = 0;
            for (size_t k = 0; k < t.expression.size(); ++k) mae += std::abs(r.output_expression[k] - t.expression[k]);
            mae /= double(std::max<size_t>(1, t.expression.size()));
            rotation_errors.push_back(rot);
            expression_errors.push_back(mae);
            line["head_rot_deg"] = rot;
            line["expr_mae"] = mae;
        }
        if (r.image) line["l2"] = r.image->l2_mean;
        per_frame.push_back(line);
    }
    auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return v.empty() ? 0.0 : s / double(v.size());
    };
    nlohmann::json report = {{"frames", results.size()},
                             {"retracked_frames", rotation_errors.size()},
                             {"expr_mae", mean(expression_errors)},
                             {"head_rot_median_deg", rotation_errors.empty() ? 0.0 : median(rotation_errors)},
                             {"reference", groundtruth_dir ? "source" : "frontal"}};
    double ms = 0;
    size_t source_lost = 0;
    for (const FrameResult& r : results) ms += r.ms, source_lost += r.source_tracked ? 0 : 1;
    report["ms_per_frame"] = ms / double(std::max<size_t>(1, results.size()));
    report["source_lost_frames"] = source_lost;
    if (compare_to) {
        std::vector<double> l2, psnr, ssim;
        for (const FrameResult& r : results) l2.push_back(r.image->l2_mean), psnr.push_back(r.image->psnr_db), ssim.push_back(r.image->ssim);
        report["l2_mean"] = mean(l2);
        report["psnr_db"] = mean(psnr);
        report["ssim"] = mean(ssim);
        report["region"] = "the true foreground dilated by 10 px";
        std::printf("self-reenactment: l2 %.4f, PSNR %.2f dB, SSIM %.4f over %zu frames\n", report["l2_mean"].get<double>(),
                    report["psnr_db"].get<double>(), report["ssim"].get<double>(), results.size());
    }
    std::printf("re-tracked output against the source's truth: expression MAE %.4f, head rotation median %.2f deg (%zu of %zu frames re-tracked)\n",
                report["expr_mae"].get<double>(), report["head_rot_median_deg"].get<double>(), rotation_errors.size(), results.size());
    std::printf("%.0f ms per frame (reenactment, without the evaluation)\n", report["ms_per_frame"].get<double>());
    report["per_frame"] = per_frame;
    if (picture_path && !tiles.empty()) {
        std::vector<cv::Mat> rows;
        for (const auto& t : tiles) {
            std::vector<cv::Mat> row{t[0], t[1]};
            if (!t[2].empty()) row.push_back(t[2]);
            cv::Mat joined;
            cv::hconcat(row, joined);
            rows.push_back(joined);
        }
        cv::Mat sheet;
        cv::vconcat(rows, sheet);
        if (auto ok = write_picture_png(*picture_path, sheet); !ok) return fail("--side-by-side: " + ok.error().reason);
    }
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) return fail("--json: " + ok.error().reason);
    return 0;
}

}  // namespace headon::cli
