// `headon landmarks`: 68 facial landmarks on an image, a folder of hand-labelled images or a
// sequence with ground truth, with the NME against the labels (compute/landmarks).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "apps/headon/commands.h"
#include "compute/landmarks/dlib_landmarks.h"
#include "compute/landmarks/landmark_eval.h"
#include "compute/landmarks/landmark_file.h"
#include "compute/landmarks/landmark_metrics.h"
#include "engine/io/atomic_file.h"
#include "engine/io/image_io.h"
#include "engine/io/image_write.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::cli {
namespace {

using namespace headon::landmarks;

void print_landmarks_help() {
    std::puts(
        "usage: headon landmarks (--image FILE | --faces DIR | --sequence DIR) [options]\n"
        "  --image FILE        find the best-scoring face and fit 68 landmarks (iBUG order)\n"
        "    --truth FILE      .pts or .ljson labels: fit the detected face on the labelled one, print the NME\n"
        "                      (mean distance / the labels' outer-eye-corner distance, points 36 and 45)\n"
        "    --out FILE.png    the image with the landmarks (green; labels red)\n"
        "    --save-pts FILE   the landmarks as a .pts file (1-based, as iBUG writes them)\n"
        "  --faces DIR         every image in DIR with a .pts or .ljson of the same name: NME per image and mean\n"
        "  --sequence DIR      a sequence with ground-truth landmarks_2d (headon synth): tracked, NME per frame\n"
        "    --first N --last M      frames (default all)\n"
        "    --search-every-frame    run the face search on every frame instead of tracking\n"
        "    --check-every N         tracked frames between sanity searches (default 10, 0: never)\n"
        "  --model FILE        dlib 68-point predictor (default $HEADON_LANDMARK_MODEL or\n"
        "                      /usr/share/dlib/shape_predictor_68_face_landmarks.dat; iBUG 300-W: non-commercial)\n"
        "  --upsample N        double the image N (0..2) times before the face search (finds faces < 80 px; default 0);\n"
        "                      with labels, a labelled face not found is searched for once more at N + 1\n"
        "  --upsample-fixed    never search at N + 1\n"
        "  --json FILE         write the figures (nme_mean, nme_inner_mean, per image / per frame, ms)\n"
        "Exit 1 on bad input (missing or corrupt image or labels) or when no face is found.");
}

Result<void> write_overlay(const std::filesystem::path& path, Image<glm::u8vec3> image, const LandmarkPoints& points,
                           const LandmarkPoints* truth) {
    cv::Mat rgb(image.height, image.width, CV_8UC3, image.pixels.data());
    const int radius = std::max(1, std::min(image.width, image.height) / 300);
    // cv::circle's centre is a pixel index: the engine's +0.5 centre convention taken off.
    auto draw = [&](const LandmarkPoints& p, cv::Scalar rgb_colour) {
        for (const glm::dvec2& q : p)
            cv::circle(rgb, cv::Point(int(std::lround(q.x - 0.5)), int(std::lround(q.y - 0.5))), radius, rgb_colour,
                       cv::FILLED);
    };
    if (truth) draw(*truth, cv::Scalar(230, 40, 40));
    draw(points, cv::Scalar(40, 230, 40));
    return io::write_png_rgb(path, image);
}

struct Labelled {
    std::filesystem::path image, labels;
};

std::vector<Labelled> labelled_images(const std::filesystem::path& dir) {
    std::vector<Labelled> found;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        const std::string ext = entry.path().extension().string();
        if (ext == ".pts" || ext == ".ljson" || ext == ".txt" || ext == ".xml" || ext == ".xsl") continue;
        for (const char* label_ext : {".pts", ".ljson"}) {
            std::filesystem::path labels = entry.path();
            labels.replace_extension(label_ext);
            if (std::filesystem::exists(labels)) {
                found.push_back({entry.path(), labels});
                break;
            }
        }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.image < b.image; });
    return found;
}

int fail(const std::string& message) {
    std::fprintf(stderr, "headon landmarks: %s\n", message.c_str());
    return 1;
}

// One image: detect, fit, and with labels the NME. Returns the JSON record, or an error.
// `finer` (may be null): the same detector searching the image doubled once more, tried when the
// labelled face is not among the first search's faces (faces under ~80 px, or one the coarser
// pyramid scores below threshold).
Result<nlohmann::json> run_image(LandmarkDetector& detector, LandmarkDetector* finer, const std::filesystem::path& image_path,
                                 const std::optional<std::filesystem::path>& truth_path,
                                 const std::optional<std::filesystem::path>& overlay,
                                 const std::optional<std::filesystem::path>& save_pts) {
    std::optional<LandmarkPoints> truth;
    if (truth_path) {
        auto t = read_landmark_file(*truth_path);
        if (!t) return t.error();
        truth = *t;
    }
    auto image = io::read_color(image_path);
    if (!image) return image.error();
    const GreyImage grey = to_grey(*image);
    const std::optional<FaceBox> labelled = truth ? std::optional<FaceBox>(bounding_box(*truth)) : std::nullopt;
    ImageFit fit = fit_face(detector, grey, labelled);
    bool refined = false;
    if (!fit.detection && finer) {
        const double first_ms = fit.detect_ms;
        fit = fit_face(*finer, grey, labelled);
        fit.detect_ms += first_ms;
        refined = true;
    }
    if (!fit.detection && fit.faces > 0)
        return make_error("none of the " + std::to_string(fit.faces) + " face(s) found in " + quoted(image_path) +
                          " is the labelled one in " + quoted(*truth_path));
    if (!fit.detection) return make_error("no face found in " + quoted(image_path) + " (try --upsample 1 for small faces)");
    nlohmann::json record = {{"image", image_path.string()},         {"faces", fit.faces},
                             {"detection_score", fit.detection->score}, {"detect_ms", fit.detect_ms},
                             {"fit_ms", fit.fit_ms}, {"searched_finer", refined}};
    std::printf("%s: %d face(s)%s, fitted score %.2f, detect %.1f ms, fit %.1f ms", image_path.filename().c_str(),
                fit.faces, refined ? " on the image doubled once more" : "", fit.detection->score, fit.detect_ms,
                fit.fit_ms);
    if (truth) {
        const double all = nme(fit.points, *truth).value(), inner = nme(fit.points, *truth, inner_points()).value();
        record["nme"] = all, record["nme_inner"] = inner;
        std::printf(", NME %.2f %% (inner 51: %.2f %%)", 100 * all, 100 * inner);
    }
    std::printf("\n");
    if (overlay)
        if (auto ok = write_overlay(*overlay, *image, fit.points, truth ? &*truth : nullptr); !ok) return ok.error();
    if (save_pts)
        if (auto ok = write_pts(*save_pts, fit.points); !ok) return ok.error();
    return record;
}

}  // namespace

int run_landmarks(Args& args) {
    if (args.flag("--help")) {
        print_landmarks_help();
        return 0;
    }
    const auto image = args.value("--image"), faces_dir = args.value("--faces"), sequence_dir = args.value("--sequence");
    const auto truth = args.value("--truth"), out = args.value("--out"), save_pts = args.value("--save-pts");
    const auto model = args.value("--model"), json_path = args.value("--json");
    const bool upsample_fixed = args.flag("--upsample-fixed");
    const int upsample = args.integer("--upsample", 0, 0, 2);
    const int first = args.integer("--first", 0, 0, 10000000), last = args.integer("--last", -1, -1, 10000000);
    const int check_every = args.integer("--check-every", TrackerParams{}.check_every, 0, 100000);
    const bool search_every_frame = args.flag("--search-every-frame");
    if (!args.finish("landmarks")) return 2;
    if (int(image.has_value()) + int(faces_dir.has_value()) + int(sequence_dir.has_value()) != 1) {
        std::fprintf(stderr, "headon landmarks: give exactly one of --image, --faces, --sequence\n");
        print_landmarks_help();
        return 2;
    }
    auto detector = make_dlib_detector({.model_path = model.value_or(""), .upsample = upsample});
    if (!detector) return fail(detector.error().reason);
    // With labels, a labelled face the search missed is searched for once more on a doubled image.
    std::unique_ptr<LandmarkDetector> finer;
    if ((truth || faces_dir) && !upsample_fixed && upsample < 3) {
        auto made = make_dlib_detector({.model_path = model.value_or(""), .upsample = upsample + 1});
        if (!made) return fail(made.error().reason);
        finer = std::move(*made);
    }

    nlohmann::json report = {{"detector", (*detector)->name()}};
    if (image) {
        auto record = run_image(**detector, finer.get(), *image, truth, out, save_pts);
        if (!record) return fail(record.error().reason);
        report.update(*record);
    } else if (faces_dir) {
        std::error_code ec;
        if (!std::filesystem::is_directory(*faces_dir, ec)) return fail("no such folder " + headon::quoted(*faces_dir));
        const std::vector<Labelled> items = labelled_images(*faces_dir);
        if (items.empty()) return fail("no image with a .pts or .ljson beside it in " + headon::quoted(*faces_dir));
        std::vector<double> all, inner;
        report["images"] = nlohmann::json::array();
        for (const Labelled& item : items) {
            auto record = run_image(**detector, finer.get(), item.image, item.labels, std::nullopt, std::nullopt);
            if (!record) return fail(record.error().reason);
            all.push_back((*record)["nme"]), inner.push_back((*record)["nme_inner"]);
            report["images"].push_back(*record);
        }
        report["nme_mean"] = mean(all), report["nme_inner_mean"] = mean(inner);
        report["nme_max"] = *std::max_element(all.begin(), all.end());
        std::printf("mean NME over %zu images: %.2f %% (inner 51: %.2f %%)\n", items.size(), 100 * mean(all),
                    100 * mean(inner));
    } else {
        auto sequence = io::open_sequence(*sequence_dir);
        if (!sequence) return fail(sequence.error().reason);
        SequenceEvalOptions options{.first = first, .last = last, .track = !search_every_frame};
        options.tracker.check_every = check_every;
        auto eval = evaluate_sequence(**detector, *sequence, options);
        if (!eval) return fail(eval.error().reason);
        report["frames"] = nlohmann::json::array();
        std::vector<double> ms;
        for (const FrameEvaluation& f : eval->frames) {
            nlohmann::json fr = {{"frame", f.frame}, {"found", f.found}, {"ms", f.ms}};
            if (f.found) {
                fr["source"] = f.source == FitSource::detected ? "detected" : "tracked";
                fr["nme"] = f.nme_all, fr["nme_inner"] = f.nme_inner;
                fr["px"] = f.px_all, fr["px_inner"] = f.px_inner;
                nlohmann::json points = nlohmann::json::array();
                for (const glm::dvec2& p : f.points) points.push_back({p.x, p.y});
                fr["landmarks_2d"] = points;
            }
            if (f.lost != LostReason::none) fr["lost"] = lost_reason_name(f.lost);
            report["frames"].push_back(fr);
            ms.push_back(f.ms);
        }
        const TrackerStats& s = eval->stats;
        report["frame_count"] = int(eval->frames.size()), report["missed"] = eval->missed;
        report["searches"] = s.searches, report["tracked"] = s.tracked;
        report["lost"] = s.lost[1] + s.lost[2] + s.lost[3] + s.lost[4] + s.lost[5] + s.lost[6];
        nlohmann::json lost_by = nlohmann::json::object();
        for (int r = 1; r < 7; ++r) lost_by[lost_reason_name(LostReason(r))] = s.lost[r];
        report["lost_by_reason"] = lost_by;
        report["nme_mean"] = eval->mean_nme_all, report["nme_inner_mean"] = eval->mean_nme_inner;
        report["median_detected_ms"] = eval->median_detected_ms, report["median_tracked_ms"] = eval->median_tracked_ms;
        report["mean_ms"] = mean(ms);
        std::printf("%zu frames: %d searched, %d tracked, %d without a face, %d fits lost; NME %.2f %% (inner 51: "
                    "%.2f %%); median %.1f ms searched, %.1f ms tracked\n",
                    eval->frames.size(), s.searches, s.tracked, eval->missed, int(report["lost"]),
                    100 * eval->mean_nme_all, 100 * eval->mean_nme_inner, eval->median_detected_ms,
                    eval->median_tracked_ms);
        if (eval->missed == int(eval->frames.size())) return fail("no face found in any frame of " + headon::quoted(*sequence_dir));
    }
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, report.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    return 0;
}

}  // namespace headon::cli
