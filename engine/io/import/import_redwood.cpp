// Redwood / Open3D test data (Open3D's old examples/TestData, ../shared/data/rgbd/open3d_testdata):
//   SRC/camera_primesense.json (Open3D PinholeCameraIntrinsic: width, height, intrinsic_matrix
//   column-major), SRC/RGBD/{color/*.jpg|png, depth/*.png}, optional RGBD/rgbd.match (pairs) and
//   RGBD/trajectory.log (Open3D .log: "id id n" then a 4×4 camera-to-world per frame).
// SRC may also be the RGBD folder itself (the camera file is then looked for there and in its parent).
//  - Timestamps: none; frame index / 30 Hz (nominal).
//  - Intrinsics: the camera file's K (integer centres) → cx, cy + 0.5, for both streams; depth and
//    colour are registered (one rendered camera for ICL-NUIM; OpenNI registration for Redwood
//    captures), so depth_to_color is the identity. Without a camera file: Open3D's PrimeSense
//    default (525, 525, 319.5, 239.5), with a note.
//  - Depth: uint16 mm PNG copied. Colour: JPEG/PNG bytes copied.
//  - Ground truth: trajectory.log, unchanged. odometry.log (an estimate, not ground truth) is ignored.
#include <exception>
#include <fstream>
#include <sstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "engine/io/import/import_common.h"
#include "engine/io/sequence_json.h"

namespace headon::io {
namespace {


Result<std::filesystem::path> find_frames_dir(const std::filesystem::path& src) {
    std::error_code ec;
    for (const auto& dir : {src, src / "RGBD"})
        if (std::filesystem::is_directory(dir / "depth", ec) && std::filesystem::is_directory(dir / "color", ec))
            return dir;
    return make_error("Redwood dataset " + quoted(src) + ": no color/ and depth/ folders in it nor in RGBD/");
}

struct PinholeFile {
    int width = 0, height = 0;
    double fx = 0, fy = 0, cx = 0, cy = 0;
};

Result<PinholeFile> read_camera_json(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in) return make_error("Redwood camera file " + quoted(path) + ": cannot open for reading");
    std::stringstream text;
    text << in.rdbuf();
    try {
        const nlohmann::json j = nlohmann::json::parse(text.str());
        const auto& k = j.at("intrinsic_matrix");
        if (!k.is_array() || k.size() != 9)
            return make_error("Redwood camera file " + quoted(path) + ": field 'intrinsic_matrix': expected 9 numbers");
        PinholeFile p;
        p.width = j.at("width").get<int>();
        p.height = j.at("height").get<int>();
        // Column-major, as Open3D writes Eigen matrices: [fx 0 0, 0 fy 0, cx cy 1].
        p.fx = k[0].get<double>();
        p.fy = k[4].get<double>();
        p.cx = k[6].get<double>();
        p.cy = k[7].get<double>();
        if (p.fx <= 0 || p.fy <= 0 || k[8].get<double>() != 1.0)
            return make_error("Redwood camera file " + quoted(path) +
                              ": field 'intrinsic_matrix' is not a column-major pinhole K");
        return p;
    } catch (const std::exception& e) {
        return make_error("Redwood camera file " + quoted(path) + ": " + e.what());
    }
}

// Open3D .log: per entry a metadata line of 3 integers (the first is the frame index) and 4 rows.
Result<std::vector<std::pair<int, glm::dmat4>>> read_log(const std::filesystem::path& path) {
    auto lines = read_number_lines(path, "Redwood trajectory");
    if (!lines) return lines.error();
    if (lines->size() % 5 != 0)
        return make_error("Redwood trajectory " + quoted(path) + ": " + std::to_string(lines->size()) +
                          " lines of numbers, expected entries of 5 (metadata + 4 matrix rows)");
    std::vector<std::pair<int, glm::dmat4>> entries;
    for (size_t e = 0; e < lines->size(); e += 5) {
        const auto& meta = (*lines)[e];
        if (meta.numbers.size() != 3)
            return make_error("Redwood trajectory " + quoted(path) + ", line " + std::to_string(meta.line) +
                              ": expected 3 metadata numbers");
        glm::dmat4 m(1.0);
        for (int row = 0; row < 4; ++row) {
            const auto& l = (*lines)[e + 1 + size_t(row)];
            if (l.numbers.size() != 4)
                return make_error("Redwood trajectory " + quoted(path) + ", line " + std::to_string(l.line) +
                                  ": expected a matrix row of 4 numbers");
            for (int col = 0; col < 4; ++col) m[col][row] = l.numbers[size_t(col)];
        }
        if (std::string problem = rigid_transform_problem(m); !problem.empty())
            return make_error("Redwood trajectory " + quoted(path) + ", line " + std::to_string((*lines)[e + 1].line) +
                              ": " + problem);
        entries.emplace_back(int(meta.numbers[0]), m);
    }
    return entries;
}

}  // namespace

Result<std::unique_ptr<Importer>> open_redwood_importer(const std::filesystem::path& src, const ImportOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(src, ec)) return make_error("Redwood dataset " + quoted(src) + ": no such directory");
    auto frames_dir = find_frames_dir(src);
    if (!frames_dir) return frames_dir.error();
    std::vector<std::string> notes;

    // Pairs: rgbd.match when present (the dataset's own pairing), else both folders in name order.
    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> pairs;  // (depth, colour)
    const auto match = *frames_dir / "rgbd.match";
    if (std::filesystem::is_regular_file(match, ec)) {
        std::ifstream in(match);
        std::string line;
        for (int number = 1; std::getline(in, line); ++number) {
            std::istringstream tokens(line);
            std::string depth, color;
            if (!(tokens >> depth)) continue;
            if (!(tokens >> color))
                return make_error("Redwood match file " + quoted(match) + ", line " + std::to_string(number) +
                                  ": expected 'depth/NAME color/NAME'");
            pairs.emplace_back(*frames_dir / depth, *frames_dir / color);
        }
    } else {
        const auto depth = import::list_files(*frames_dir / "depth", {".png"});
        const auto color = import::list_files(*frames_dir / "color", {".jpg", ".jpeg", ".png"});
        if (depth.size() != color.size())
            return make_error("Redwood dataset " + quoted(*frames_dir) + ": " + std::to_string(depth.size()) +
                              " depth and " + std::to_string(color.size()) + " colour images, and no rgbd.match");
        for (size_t i = 0; i < depth.size(); ++i) pairs.emplace_back(depth[i], color[i]);
    }
    if (pairs.empty()) return make_error("Redwood dataset " + quoted(*frames_dir) + ": no frames");
    for (const auto& [depth, color] : pairs)
        for (const auto& file : {depth, color})
            if (!std::filesystem::is_regular_file(file, ec))
                return make_error("Redwood dataset " + quoted(*frames_dir) + ": " + quoted(file) + " is missing");

    SequenceInfo info;
    info.sensor = "PrimeSense (Redwood / Open3D test data)";
    DepthStream depth;
    if (auto ok = import::stream_size_from(pairs.front().first, depth.width, depth.height); !ok) return ok.error();
    ColorStream color;
    if (auto ok = import::stream_size_from(pairs.front().second, color.width, color.height); !ok) return ok.error();
    PinholeFile k{0, 0, 525.0, 525.0, 319.5, 239.5};
    std::optional<std::filesystem::path> camera_file;
    for (const auto& dir : {src, *frames_dir, frames_dir->parent_path()})
        if (std::filesystem::is_regular_file(dir / "camera_primesense.json", ec)) {
            camera_file = dir / "camera_primesense.json";
            break;
        }
    if (camera_file) {
        auto read = read_camera_json(*camera_file);
        if (!read) return read.error();
        k = *read;
        if (k.width != depth.width || k.height != depth.height)
            return make_error("Redwood camera file " + quoted(*camera_file) + " is for " + std::to_string(k.width) + "x" +
                              std::to_string(k.height) + ", the depth images are " + std::to_string(depth.width) + "x" +
                              std::to_string(depth.height));
    } else {
        notes.push_back("no camera_primesense.json: Open3D's PrimeSense default 525, 525, 319.5, 239.5");
    }
    depth.calibration = import::integer_centre_calibration(k.fx, k.fy, k.cx, k.cy, depth.width, depth.height);
    color.calibration = import::integer_centre_calibration(k.fx, k.fy, k.cx, k.cy, color.width, color.height);
    info.depth = depth;
    info.color = color;
    info.depth_to_color = glm::dmat4(1.0);
    import::apply_color_override(info, options, notes);
    info.provenance = {{"importer", "redwood"},
                       {"source", std::filesystem::absolute(src, ec).string()},
                       {"timestamps", "frame index / 30 Hz (the dataset has none)"}};

    std::vector<WriterFrame> frames;
    for (size_t i = 0; i < pairs.size(); ++i) {
        WriterFrame f;
        f.timestamp_us = import::nominal_timestamp_us(int64_t(i), 30.0);
        f.depth = pairs[i].first;
        f.color = pairs[i].second;
        frames.push_back(std::move(f));
    }
    const auto log = *frames_dir / "trajectory.log";
    if (std::filesystem::is_regular_file(log, ec)) {
        auto entries = read_log(log);
        if (!entries) return entries.error();
        for (const auto& [id, pose] : *entries) {
            if (id < 0 || size_t(id) >= frames.size())
                return make_error("Redwood trajectory " + quoted(log) + ": entry for frame " + std::to_string(id) +
                                  ", but there are " + std::to_string(frames.size()) + " frames");
            frames[size_t(id)].groundtruth.camera_to_world = pose;
        }
        info.groundtruth_description = {
            {"camera_to_world", "Open3D trajectory.log: camera to world, metres (ICL-NUIM / Redwood ground truth)"}};
        notes.push_back(std::to_string(entries->size()) + " poses from trajectory.log");
    }
    return std::unique_ptr<Importer>(
        std::make_unique<import::ListImporter>(std::move(info), std::move(frames), std::move(notes), options));
}

}  // namespace headon::io
