#include "compute/eyes/eye_calibration.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "compute/eyes/eye_textures.h"
#include "compute/eyes/gaze_metrics.h"
#include "engine/io/sequence.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::eyes {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The depth stream's camera; colour must be registered to it (the crop samples colour at the
// depth camera's pose).
Result<Intrinsics> sequence_camera(const io::Sequence& s) {
    if (!s.info.depth || !s.info.depth->calibration)
        return make_error(quoted(s.dir) + ": the eye calibration needs a depth stream with intrinsics");
    if (!s.info.color) return make_error(quoted(s.dir) + ": the eye calibration needs a colour stream");
    if (s.info.color->width != s.info.depth->width || s.info.color->height != s.info.depth->height)
        return make_error(quoted(s.dir) + ": colour and depth differ in size (the eye crop needs registered streams)");
    if (s.info.depth_to_color) {
        const glm::dmat4 d = *s.info.depth_to_color - glm::dmat4(1.0);
        double off = 0;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) off = std::max(off, std::abs(d[c][r]));
        if (off > 1e-6) return make_error(quoted(s.dir) + ": depth_to_color is not the identity (the eye crop needs registered streams)");
    }
    return s.info.depth->calibration->pinhole;
}

std::string describe(const Intrinsics& k) {
    char text[160];
    std::snprintf(text, sizeof(text), "%dx%d, fx %.3f fy %.3f cx %.3f cy %.3f", k.width, k.height, k.fx, k.fy, k.cx, k.cy);
    return text;
}

bool same_camera(const Intrinsics& a, const Intrinsics& b) {
    auto close = [](double x, double y) { return std::abs(x - y) <= 1e-6 * std::max(1.0, std::abs(x)); };
    return a.width == b.width && a.height == b.height && close(a.fx, b.fx) && close(a.fy, b.fy) && close(a.cx, b.cx) &&
           close(a.cy, b.cy);
}

struct LoadedFrame {
    Image<uint16_t> depth_mm;
    Image<glm::u8vec3> color;
};

Result<LoadedFrame> load_frame(const io::Sequence& s, size_t index) {
    auto frame = io::read_frame(s, index);
    if (!frame) return frame.error();
    LoadedFrame out{std::move(frame->depth_raw), std::move(frame->color)};
    if (s.info.depth->encoding == io::DepthEncoding::exr_f32) {
        out.depth_mm = Image<uint16_t>(frame->depth_m.width, frame->depth_m.height);
        for (size_t p = 0; p < out.depth_mm.pixels.size(); ++p)
            out.depth_mm.pixels[p] = uint16_t(std::clamp(std::lround(frame->depth_m.pixels[p] * 1000.0), 0L, 65535L));
    } else if (std::abs(s.info.depth->unit_m - 0.001) > 1e-12) {
        for (uint16_t& v : out.depth_mm.pixels)
            v = uint16_t(std::clamp(std::lround(v * s.info.depth->unit_m * 1000.0), 0L, 65535L));
    }
    return out;
}

std::string frame_name(const io::Sequence& s, size_t index) {
    return quoted(s.dir / s.frames[index].depth_file) + " (frame " + std::to_string(index) + ")";
}

Result<std::array<glm::dvec2, k_eye_landmarks>> eye_landmarks(landmarks::LandmarkDetector& detector,
                                                               const Image<glm::u8vec3>& color, const std::string& where) {
    const landmarks::GreyImage grey = landmarks::to_grey(color);
    const auto faces = detector.detect_faces(grey);
    if (faces.empty()) return make_error("no face found in " + where + " (the eye crop is placed from its eye landmarks)");
    const landmarks::LandmarkPoints points = detector.fit(grey, faces.front().box);
    std::array<glm::dvec2, k_eye_landmarks> eyes{};
    for (int i = 0; i < k_eye_landmarks; ++i) eyes[size_t(i)] = points[size_t(k_first_eye_landmark + i)];
    return eyes;
}

double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

Result<EyeCalibration> calibrate_eyes(gpu::Context& context, landmarks::LandmarkDetector& detector,
                                      const EyeCalibrationInput& input, const EyeCalibrationParams& params,
                                      const EyeProgress& progress) {
    namespace fs = std::filesystem;
    const auto started = Clock::now();
    EyeCalibration out;
    // The proxy and its body poses.
    std::error_code ec;
    io::TriangleMesh proxy_file;
    std::vector<glm::dmat4> body_poses = input.body_camera_to_proxy;
    if (!input.proxy_mesh) {
        if (!fs::is_regular_file(input.proxy, ec)) return make_error("the proxy mesh " + quoted(input.proxy) + " does not exist");
        auto read = io::read_ply(input.proxy);
        if (!read) return read.error();
        proxy_file = std::move(*read);
        fs::path poses_path = input.proxy;
        poses_path.replace_extension();
        poses_path += ".poses.txt";
        if (!fs::is_regular_file(poses_path, ec))
            return make_error("the proxy's body poses " + quoted(poses_path) + " do not exist (written by headon reconstruct)");
        auto poses = io::read_tum_trajectory(poses_path);
        if (!poses) return poses.error();
        if (poses->empty()) return make_error(quoted(poses_path) + " holds no pose");
        body_poses.clear();
        for (const io::TumPose& pose : *poses) body_poses.push_back(io::to_matrix(pose));
    }
    if (body_poses.empty()) return make_error("the proxy has no body poses");
    const io::TriangleMesh* proxy = input.proxy_mesh ? input.proxy_mesh : &proxy_file;

    auto sequence = io::open_sequence(input.sequence);
    if (!sequence) return sequence.error();
    auto camera = sequence_camera(*sequence);
    if (!camera) return camera.error();
    std::optional<io::Sequence> body;
    if (input.body) {
        auto opened = io::open_sequence(*input.body, {.check_image_headers = false});
        if (!opened) return opened.error();
        if (!opened->info.depth || !opened->info.depth->calibration)
            return make_error(quoted(*input.body) + ": the body sequence has no depth intrinsics");
        const Intrinsics body_camera = opened->info.depth->calibration->pinhole;
        if (!same_camera(*camera, body_camera))
            return make_error(quoted(input.sequence) + ": its camera (" + describe(*camera) + ") differs from the body sequence's " +
                              quoted(*input.body) + " (" + describe(body_camera) +
                              "): intrinsics/size differ, an eye sequence of another camera");
        body = std::move(*opened);
    }
    if (input.groundtruth && !body) return make_error("the ground-truth evaluation needs the body sequence");
    const size_t n = sequence->frames.size();
    const int k_count = params.grid.count();
    if (n < size_t(k_count) + 1)
        return make_error(quoted(input.sequence) + ": " + std::to_string(n) + " frames are too few for " +
                          std::to_string(k_count) + " gaze targets");

    auto tracker = icp::ProxyTracker::create(context, *camera, *proxy, params.tracker);
    if (!tracker) return tracker.error();

    // The first frame: ICP from every k-th body pose, twice (keyframes lie up to ~10° apart), the
    // best agreement kept, then refined once more.
    const auto tracking_started = Clock::now();
    auto current = load_frame(*sequence, 0);  // the frame being worked on, frame 0 first
    if (!current) return current.error();
    const size_t candidates = std::min(body_poses.size(), size_t(std::max(1, params.start_candidates)));
    double best_agreement = -1;
    glm::dmat4 best_pose(1.0);
    for (size_t c = 0; c < candidates; ++c) {
        const size_t index = c * body_poses.size() / candidates;
        const glm::dmat4 start = glm::inverse(body_poses[index]);  // proxy → body camera `index`
        auto once = (*tracker)->align(current->depth_mm, start);
        if (!once) return once.error();
        auto twice = (*tracker)->align(current->depth_mm, once->camera_from_proxy);
        if (!twice) return twice.error();
        if (twice->agreement > best_agreement)
            best_agreement = twice->agreement, best_pose = twice->camera_from_proxy, out.start_candidate = index;
        if (progress) {
            char details[96];
            std::snprintf(details, sizeof(details), "body pose %zu: %.1f %% agree, median %.2f mm (best %.1f %%)", index,
                          100 * twice->agreement, twice->median_difference_mm, 100 * best_agreement);
            progress("start search", c + 1, candidates, details);
        }
    }
    auto refined = (*tracker)->align(current->depth_mm, best_pose);
    if (!refined) return refined.error();
    if (refined->agreement < params.min_agreement) {
        char text[320];
        std::snprintf(text, sizeof(text),
                      "eye sequence does not match the proxy: at the best start (body pose %zu) only %.0f %% of the proxy's "
                      "%zu drawn pixels with depth lie within %.0f mm of %s (median %.1f mm; at least %.0f %% needed)",
                      out.start_candidate, 100 * refined->agreement, refined->compared, 1000 * params.tracker.agreement_m,
                      frame_name(*sequence, 0).c_str(), refined->median_difference_mm, 100 * params.min_agreement);
        return make_error(text);
    }

    // The crop, from the first frame's eye landmarks on the proxy.
    const auto landmarks_started = Clock::now();
    auto eye_points = eye_landmarks(detector, current->color, quoted(sequence->dir / sequence->frames[0].color_file));
    if (!eye_points) return eye_points.error();
    auto drawn = (*tracker)->draw_depth(refined->camera_from_proxy);
    if (!drawn) return drawn.error();
    auto lifted = lift_points(*eye_points, *drawn, *camera, refined->camera_from_proxy);
    if (!lifted) return lifted.error();
    auto crop = make_crop_geometry(*lifted, refined->camera_from_proxy, params.crop_width);
    if (!crop) return crop.error();
    out.crop = *crop;
    const double landmark_seconds = seconds_since(landmarks_started);

    // Every frame: its pose (from the previous one), then its crop.
    std::vector<Image<glm::vec3>> crops(n);
    std::vector<std::vector<float>> appearance(n);
    for (size_t i = 0; i < n; ++i) {
        icp::ProxyAlignment a = *refined;
        if (i > 0) {
            auto frame = load_frame(*sequence, i);
            if (!frame) return frame.error();
            auto aligned = (*tracker)->align(frame->depth_mm, out.camera_from_proxy.back());
            if (!aligned) return aligned.error();
            if (aligned->agreement < params.min_agreement) {
                char text[200];
                std::snprintf(text, sizeof(text), "eye sequence does not match the proxy at %s: %.0f %% of the drawn pixels agree",
                              frame_name(*sequence, i).c_str(), 100 * aligned->agreement);
                return make_error(text);
            }
            a = *aligned;
            *current = std::move(*frame);
        }
        out.alignments.push_back(a);
        out.camera_from_proxy.push_back(a.camera_from_proxy);
        crops[i] = crop_eyes(current->color, *camera, out.crop, a.camera_from_proxy);
        appearance[i] = appearance_vector(crops[i]);
        if (progress) {
            char details[64];
            std::snprintf(details, sizeof(details), "%.1f %% agree, %.0f inliers", 100 * a.agreement, a.inliers);
            progress("frame", i + 1, n, details);
        }
    }
    const double tracking_seconds = seconds_since(tracking_started) - landmark_seconds;

    // Gaze classes from the crops.
    const auto gaze_started = Clock::now();
    std::vector<double> steps;
    for (size_t i = 1; i < n; ++i) steps.push_back(double(sequence->frames[i].timestamp_us - sequence->frames[i - 1].timestamp_us));
    const double fps = 1e6 / std::max(1.0, median(steps));
    GazeSegmentationParams gaze_params = params.gaze;
    gaze_params.fixations = k_count;
    out.gaze = segment_gaze(appearance, fps, gaze_params);
    const double gaze_seconds = seconds_since(gaze_started);

    // One texture per class: its fixation frames with the lid still, or its closed frames.
    const auto texture_started = Clock::now();
    for (int k = 0; k <= k_count; ++k) {
        EyeClass c;
        c.id = k;
        c.closed = k == k_count;
        if (!c.closed) c.yaw_deg = params.grid.yaw_deg(k), c.pitch_deg = params.grid.pitch_deg(k);
        std::vector<const Image<glm::vec3>*> members;
        for (size_t i = 0; i < n; ++i)
            if (out.gaze.labels[i] == k && (c.closed || out.gaze.lid_still[i]))
                c.frames.push_back(i), members.push_back(&crops[i]);
        if (members.empty())  // e.g. no blink: the class keeps an empty (black) texture
            c.texture = Image<glm::u8vec3>(out.crop.width, out.crop.height);
        else
            c.texture = to_rgb8(median_texture(members));
        out.classes.push_back(std::move(c));
    }
    const double texture_seconds = seconds_since(texture_started);

    if (input.groundtruth) {
        std::vector<GazeTruth> truth(n);
        std::vector<glm::dmat4> true_poses(n);
        const io::FrameGroundTruth& body0 = io::frame_groundtruth(*body, 0);
        if (!body0.head_pose || !body0.head_pose->head_to_camera)
            return make_error(quoted(*input.body) + ": no head_pose ground truth for frame 0");
        const glm::dmat4 head_to_proxy = *body0.head_pose->head_to_camera;  // the proxy frame is the first body camera
        for (size_t i = 0; i < n; ++i) {
            const io::FrameGroundTruth& g = io::frame_groundtruth(*sequence, i);
            if (!g.head_pose || !g.head_pose->head_to_camera || !g.extra.contains("gaze"))
                return make_error(quoted(input.sequence) + ": frame " + std::to_string(i) + " has no head_pose or gaze ground truth");
            const nlohmann::json& gaze = g.extra["gaze"];
            if (gaze.contains("class")) truth[i].fixation = gaze["class"].get<int>();
            truth[i].closed = gaze.value("closed", false);
            true_poses[i] = *g.head_pose->head_to_camera * glm::inverse(head_to_proxy);
        }
        const GazeScore score = score_gaze(out.gaze.labels, truth, k_count);
        const PoseErrors errors = pose_errors(out.camera_from_proxy, true_poses, glm::dvec3(head_to_proxy[3]));
        out.evaluation = {{"gaze_class_accuracy", score.accuracy()},
                          {"gaze_frames_scored", score.scored},
                          {"gaze_frames_correct", score.correct},
                          {"gaze_frames_unlabelled", score.unlabelled},
                          {"gaze_frames_unlabelled_scored", score.unlabelled_scored},
                          {"closed_frames_truth", score.closed_truth},
                          {"closed_frames_found", score.closed_found},
                          {"closed_frames_correct", score.closed_correct},
                          {"gaze_scoring", "frames the truth labels as a fixation (gaze.class) or closed (gaze.closed); "
                                           "saccade frames are not scored; a scored frame left unlabelled counts as wrong"}};
        out.evaluation["head_rotation_median_deg"] = median(errors.rotation_deg);
        out.evaluation["head_rotation_max_deg"] = max_of(errors.rotation_deg);
        out.evaluation["head_translation_median_mm"] = median(errors.translation_mm);
        out.evaluation["head_translation_max_mm"] = max_of(errors.translation_mm);
    }
    out.seconds = {{"tracking", tracking_seconds}, {"landmarks", landmark_seconds}, {"gaze_classes", gaze_seconds},
                   {"textures", texture_seconds}, {"total", seconds_since(started)}};
    return out;
}

namespace {

std::string texture_file(const EyeClass& c) {
    char name[32];
    std::snprintf(name, sizeof(name), c.closed ? "class_%02d_closed.png" : "class_%02d.png", c.id);
    return name;
}

nlohmann::json rows(const glm::dmat4& m) {
    nlohmann::json out = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) out.push_back({m[0][r], m[1][r], m[2][r], m[3][r]});
    return out;
}

}  // namespace

nlohmann::json eye_index_json(const EyeCalibration& calibration, const GazeGrid& grid) {
    nlohmann::json classes = nlohmann::json::array();
    for (const EyeClass& c : calibration.classes) {
        nlohmann::json entry = {{"id", c.id}, {"closed", c.closed}, {"texture", texture_file(c)}, {"frames", c.frames}};
        if (!c.closed) entry["yaw_deg"] = c.yaw_deg, entry["pitch_deg"] = c.pitch_deg;
        classes.push_back(std::move(entry));
    }
    nlohmann::json frames = nlohmann::json::array();
    for (size_t i = 0; i < calibration.camera_from_proxy.size(); ++i) {
        const int label = calibration.gaze.labels[i];
        frames.push_back({{"class", label < 0 ? nlohmann::json("transition") : nlohmann::json(label)},
                          {"closure", calibration.gaze.closure[i]},
                          {"agreement", calibration.alignments[i].agreement},
                          {"camera_from_proxy", rows(calibration.camera_from_proxy[i])}});
    }
    return {{"format", "headon-eyes"}, {"version", 1},
            {"grid", {{"columns", grid.columns}, {"rows", grid.rows}, {"order", "row by row from the top left"}}},
            {"crop", calibration.crop.to_json()},
            {"closed_class", grid.count()},
            {"classes", classes},
            {"frames", frames}};
}

Result<void> write_eye_calibration(const std::filesystem::path& dir, const EyeCalibration& calibration, const GazeGrid& grid) {
    std::vector<NamedTexture> textures;
    for (const EyeClass& c : calibration.classes) textures.push_back({texture_file(c), &c.texture});
    return write_eye_folder(dir, textures, eye_index_json(calibration, grid));
}

Image<glm::u8vec3> eye_class_picture(const EyeCalibration& calibration, const GazeGrid& grid) {
    std::vector<const Image<glm::u8vec3>*> cells(size_t(grid.count() + grid.columns), nullptr);
    for (const EyeClass& c : calibration.classes) {
        // The closed class sits in the middle of the row below the grid.
        const size_t cell = c.closed ? size_t(grid.count() + grid.columns / 2) : size_t(c.id);
        if (cell < cells.size()) cells[cell] = &c.texture;
    }
    // texture_sheet skips empty cells; it sizes by the first, which is class 0.
    return texture_sheet(cells, grid.columns, 2);
}

}  // namespace headon::eyes
