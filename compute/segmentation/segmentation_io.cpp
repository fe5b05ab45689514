#include "compute/segmentation/segmentation_io.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <glm/gtc/matrix_inverse.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "compute/segmentation/space_time_grabcut.h"
#include "engine/io/atomic_file.h"
#include "engine/io/atomic_folder.h"
#include "engine/io/image_io.h"
#include "engine/io/image_mat.h"
#include "engine/io/image_probe.h"
#include "engine/io/image_write.h"
#include "engine/io/sequence.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"

namespace headon::segmentation {

namespace {

constexpr const char* k_summary_file = "segmentation.json";

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

bool near_identity(const glm::dmat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (std::abs(m[c][r] - (c == r ? 1.0 : 0.0)) > 1e-9) return false;
    return true;
}

bool same_pinhole(const Intrinsics& a, const Intrinsics& b) {
    return a.width == b.width && a.height == b.height && std::abs(a.fx - b.fx) < 1e-6 && std::abs(a.fy - b.fy) < 1e-6 &&
           std::abs(a.cx - b.cx) < 1e-6 && std::abs(a.cy - b.cy) < 1e-6;
}

cv::Mat depth_metres(const io::Sequence& sequence, const io::SequenceFrame& frame) {
    if (!frame.depth_m.empty()) {
        cv::Mat mat(frame.depth_m.height, frame.depth_m.width, CV_32F);
        std::memcpy(mat.data, frame.depth_m.pixels.data(), frame.depth_m.size_bytes());
        return mat;
    }
    cv::Mat raw(frame.depth_raw.height, frame.depth_raw.width, CV_16U, const_cast<uint16_t*>(frame.depth_raw.pixels.data()));
    cv::Mat metres;
    raw.convertTo(metres, CV_32F, sequence.info.depth->unit_m);
    return metres;
}

std::string frame_name(int index) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", index);
    return name;
}

Result<void> check_target(const std::filesystem::path& dir, bool overwrite) {
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return {};
    if (!std::filesystem::is_directory(dir, ec)) return make_error(quoted(dir) + " exists and is not a folder");
    const bool empty = std::filesystem::is_empty(dir, ec);
    if (!overwrite && !empty) return make_error(quoted(dir) + " already exists (--overwrite replaces a mask folder)");
    if (!empty && !std::filesystem::exists(dir / k_summary_file, ec))
        return make_error(quoted(dir) + " is not a mask folder (no " + k_summary_file + "); not replacing it");
    return {};
}

}  // namespace

Result<LoadedSegmentationInput> load_segmentation_input(const SegmentationSources& s) {
    LoadedSegmentationInput out;
    auto sequence = io::open_sequence(s.sequence);
    if (!sequence) return make_error("--sequence: " + sequence.error().reason);
    const io::SequenceInfo& info = sequence->info;
    if (!info.color || !info.color->calibration)
        return make_error("--sequence: " + quoted(s.sequence) + " has no colour stream with intrinsics");
    const Intrinsics camera = info.color->calibration->pinhole;
    out.input.camera = camera;

    std::filesystem::path poses_path = s.proxy;
    poses_path.replace_extension();
    poses_path += ".poses.txt";
    std::vector<io::TumPose> poses_read;
    if (s.proxy_mesh) {
        out.input.proxy = s.proxy_mesh;
        poses_path = "the fused poses";
    } else {
        auto proxy = io::read_ply(s.proxy);
        if (!proxy) return make_error("--proxy: " + proxy.error().reason);
        out.input.proxy = std::make_shared<const io::TriangleMesh>(std::move(*proxy));
        auto read = io::read_tum_trajectory(poses_path);
        if (!read) return make_error("the proxy's poses: " + read.error().reason);
        poses_read = std::move(*read);
    }
    const std::vector<io::TumPose>* poses = s.proxy_mesh ? &s.proxy_poses : &poses_read;

    auto background = io::open_sequence(s.background);
    if (!background) return make_error("--background: " + background.error().reason);
    if (!background->info.color)
        return make_error("--background: " + quoted(s.background) + " has no colour stream");
    if (background->info.color->width != camera.width || background->info.color->height != camera.height)
        return make_error("--background: " + quoted(s.background) + " is " +
                          size_text(background->info.color->width, background->info.color->height) + ", the sequence " +
                          quoted(s.sequence) + " is " + size_text(camera.width, camera.height));

    // Depth helps only where it is registered to colour: the same camera (identity extrinsics).
    const glm::dmat4 colour_from_depth = info.depth_to_color.value_or(glm::dmat4(1.0));
    out.depth_used = info.depth && info.depth->calibration && info.depth_to_color && near_identity(*info.depth_to_color) &&
                     same_pinhole(info.depth->calibration->pinhole, camera);
    if (!out.depth_used)
        out.depth_note = !info.depth ? "the sequence has no depth"
                                     : "depth is not registered to colour (depth_to_color not the identity, or another camera)";
    const bool background_depth = out.depth_used && background->info.depth && background->info.depth->width == camera.width &&
                                  background->info.depth->height == camera.height;
    if (out.depth_used && !background_depth) {
        out.depth_used = false;
        out.depth_note = "the background recording has no depth of the colour camera's size";
    }

    for (size_t i = 0; i < sequence->frames.size(); ++i) {
        const int index = int(i);
        if ((s.first >= 0 && index < s.first) || (s.last >= 0 && index > s.last)) continue;
        out.frame_indices.push_back(index);
    }
    if (out.frame_indices.empty())
        return make_error("--sequence: " + quoted(s.sequence) + " has no frames in the --first/--last range (it has " +
                          std::to_string(sequence->frames.size()) + ")");

    const auto matched = io::poses_at_times(*poses, io::frame_times_us(*sequence));
    for (int index : out.frame_indices) {
        const std::optional<io::TumPose>& match = matched[size_t(index)];
        if (!match)
            return make_error("the proxy's poses " + quoted(poses_path) + " have no pose for frame " + std::to_string(index) +
                              " (t = " + std::to_string(double(sequence->frames[size_t(index)].timestamp_us) * 1e-6) +
                              " s); reconstruct the proxy from these frames");
        out.input.camera_from_proxy.push_back(colour_from_depth * glm::inverse(io::to_matrix(*match)));

        auto frame = io::read_frame(*sequence, size_t(index), {.color = true, .depth = out.depth_used});
        if (!frame) return make_error("--sequence: " + frame.error().reason);
        out.input.colour.push_back(io::mat_view(frame->color).clone());
        if (out.depth_used) out.input.depth_m.push_back(depth_metres(*sequence, *frame));

        if (s.with_groundtruth) {
            const io::FrameGroundTruth& gt = io::frame_groundtruth(*sequence, size_t(index));
            const auto masks = gt.extra.find("masks");
            if (masks == gt.extra.end() || !masks->is_object() || !masks->contains("foreground") ||
                !(*masks)["foreground"].is_string())
                return make_error("--groundtruth: " + quoted(s.sequence / io::kGroundTruthJson) + ": frame " +
                                  std::to_string(index) + " has no masks.foreground");
            const std::filesystem::path mask_path = s.sequence / (*masks)["foreground"].get<std::string>();
            // The size first (from the header): a mask of another image is the likelier mistake.
            if (auto header = io::probe_image(mask_path); header && (header->width != camera.width || header->height != camera.height))
                return make_error("--groundtruth: the true mask " + quoted(mask_path) + " is " +
                                  size_text(header->width, header->height) + ", the sequence's frames are " +
                                  size_text(camera.width, camera.height));
            auto mask = io::read_grey_png(mask_path);
            if (!mask) return make_error("--groundtruth: " + mask.error().reason);
            out.truth.push_back(io::mat_view(*mask).clone());
        }
    }

    std::vector<cv::Mat> background_colour, background_depth_m;
    for (size_t i = 0; i < background->frames.size(); ++i) {
        auto frame = io::read_frame(*background, i, {.color = true, .depth = out.depth_used});
        if (!frame) return make_error("--background: " + frame.error().reason);
        background_colour.push_back(io::mat_view(frame->color).clone());
        if (out.depth_used) background_depth_m.push_back(depth_metres(*background, *frame));
    }
    out.input.background = median_background(background_colour, background_depth_m);
    return out;
}

Result<void> write_mask_folder(const std::filesystem::path& dir_in, const std::vector<cv::Mat>& alpha,
                               const std::vector<int>& frame_indices, nlohmann::json summary, bool overwrite) {
    std::filesystem::path dir = dir_in.lexically_normal();
    if (dir.filename().empty()) dir = dir.parent_path();
    if (auto ok = check_target(dir, overwrite); !ok) return ok;
    auto folder = io::AtomicFolder::create(
        dir, [&](const std::filesystem::path& existing) { return overwrite && std::filesystem::exists(existing / k_summary_file); });
    if (!folder) return folder.error();
    nlohmann::json files = nlohmann::json::array();
    for (size_t i = 0; i < alpha.size(); ++i) {
        const std::string name = frame_name(frame_indices[i]);
        Image<uint8_t> image(alpha[i].cols, alpha[i].rows);
        for (int y = 0; y < alpha[i].rows; ++y) std::memcpy(&image.at(0, y), alpha[i].ptr<uint8_t>(y), size_t(alpha[i].cols));
        if (auto ok = io::write_png_grey(folder->partial() / name, image); !ok) return ok.error();
        files.push_back(name);
    }
    summary["frames"] = frame_indices;
    summary["files"] = files;
    if (auto ok = io::write_file_atomic(folder->partial() / k_summary_file, summary.dump(2) + "\n"); !ok) return ok.error();
    if (auto ok = check_target(dir, overwrite); !ok) return ok.error();  // may have changed meanwhile
    return folder->publish();
}

Result<void> write_segmentation_picture(const std::filesystem::path& path, const std::vector<cv::Mat>& colour,
                                        const std::vector<cv::Mat>& alpha, const std::vector<cv::Mat>& initial,
                                        int count) {
    if (colour.empty()) return make_error("cannot write " + quoted(path) + ": no frames");
    const int n = int(colour.size()), shown = std::min(n, std::max(1, count));
    std::vector<cv::Mat> tiles;
    for (int k = 0; k < shown; ++k) {
        const size_t i = shown == 1 ? 0 : size_t(k * (n - 1) / (shown - 1));
        cv::Mat bgr;
        cv::cvtColor(colour[i], bgr, cv::COLOR_RGB2BGR);
        std::vector<std::vector<cv::Point>> contours;
        cv::findContours(initial[i].clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
        cv::drawContours(bgr, contours, -1, cv::Scalar(0, 0, 255), 1);
        contours.clear();
        cv::findContours(alpha_mask(alpha[i]), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
        cv::drawContours(bgr, contours, -1, cv::Scalar(0, 255, 0), 2);
        cv::putText(bgr, "frame " + std::to_string(i), cv::Point(10, 30), cv::FONT_HERSHEY_SIMPLEX, 0.9,
                    cv::Scalar(255, 255, 255), 2);
        cv::Mat half;
        cv::resize(bgr, half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
        tiles.push_back(half);
    }
    cv::Mat sheet;
    cv::hconcat(tiles, sheet);
    std::vector<unsigned char> bytes;
    try {
        if (!cv::imencode(".png", sheet, bytes)) return make_error("cannot write " + quoted(path) + " (PNG encoding failed)");
    } catch (const cv::Exception& e) {
        return make_error("cannot write " + quoted(path) + " (OpenCV: " + e.what() + ")");
    }
    return io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace headon::segmentation
