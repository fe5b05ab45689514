#include "engine/io/seven_scenes.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <glm/ext/vector_double3.hpp>
#include <glm/geometric.hpp>

#include "engine/io/image_io.h"
#include "engine/io/number_lines.h"
#include "engine/util/quoted.h"

namespace headon::io {
namespace {

std::filesystem::path frame_file(const SevenScenesSequence& sequence, int frame_id, const char* suffix) {
    char name[64];
    std::snprintf(name, sizeof(name), "frame-%06d.%s", frame_id, suffix);
    return sequence.frames_dir / name;
}

// Ids of the frame-NNNNNN.depth.png files in `dir` (exactly six digits, as 7-Scenes writes them, so
// that the name rebuilt from the id is the name found).
std::vector<int> find_frame_ids(const std::filesystem::path& dir) {
    static const std::string prefix = "frame-", suffix = ".depth.png";
    std::vector<int> ids;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() != prefix.size() + 6 + suffix.size() || !name.starts_with(prefix) || !name.ends_with(suffix))
            continue;
        const std::string digits = name.substr(prefix.size(), 6);
        if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) continue;
        ids.push_back(std::stoi(digits));
    }
    std::sort(ids.begin(), ids.end());
    return ids;
}

Result<Intrinsics> read_intrinsics(const std::filesystem::path& path) {
    auto numbers = read_numbers(path, "camera intrinsics");
    if (!numbers) return numbers.error();
    const std::vector<double>& k = *numbers;
    if (k.size() != 9)
        return make_error("camera intrinsics " + quoted(path) + ": expected a 3x3 matrix (9 numbers), found " +
                          std::to_string(k.size()));
    // Intrinsics has no skew term, so a K with skew (or a non-pinhole last row) cannot be represented.
    const bool pinhole = k[1] == 0 && k[3] == 0 && k[6] == 0 && k[7] == 0 && k[8] == 1;
    if (!pinhole || k[0] <= 0 || k[4] <= 0)
        return make_error("camera intrinsics " + quoted(path) +
                          ": not a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
    Intrinsics intrinsics;
    intrinsics.fx = k[0];
    intrinsics.fy = k[4];
    intrinsics.cx = k[2] + 0.5;  // integer pixel centres (file) → +0.5 centres (engine, camera.h)
    intrinsics.cy = k[5] + 0.5;
    return intrinsics;
}

}  // namespace

std::filesystem::path depth_path(const SevenScenesSequence& s, int id) { return frame_file(s, id, "depth.png"); }
std::filesystem::path color_path(const SevenScenesSequence& s, int id) { return frame_file(s, id, "color.jpg"); }
std::filesystem::path pose_path(const SevenScenesSequence& s, int id) { return frame_file(s, id, "pose.txt"); }

Result<glm::dmat4> read_pose_matrix(const std::filesystem::path& path) {
    auto numbers = read_numbers(path, "pose file");
    if (!numbers) return numbers.error();
    const std::vector<double>& v = *numbers;
    if (v.size() != 16)
        return make_error("pose file " + quoted(path) + ": expected a 4x4 matrix (16 numbers), found " +
                          std::to_string(v.size()));
    glm::dmat4 m(1.0);
    for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col) m[col][row] = v[size_t(row * 4 + col)];  // file is row-major
    if (std::abs(m[0][3]) > 1e-6 || std::abs(m[1][3]) > 1e-6 || std::abs(m[2][3]) > 1e-6 ||
        std::abs(m[3][3] - 1) > 1e-6)
        return make_error("pose file " + quoted(path) + ": last row is not 0 0 0 1");
    // A rigid pose is what every consumer assumes (they invert it as Rᵀ); catching a scaled or
    // garbled matrix here is cheaper than debugging drift later.
    double worst = 0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) {
            double dot = 0;
            for (int r = 0; r < 3; ++r) dot += m[a][r] * m[b][r];
            worst = std::max(worst, std::abs(dot - (a == b ? 1.0 : 0.0)));
        }
    const double det = glm::dot(glm::dvec3(m[0]), glm::cross(glm::dvec3(m[1]), glm::dvec3(m[2])));
    if (worst > 1e-3 || det < 0)
        return make_error("pose file " + quoted(path) + ": rotation part is not orthonormal with determinant +1");
    return m;
}

Result<SevenScenesSequence> open_seven_scenes(const std::filesystem::path& dir) {
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return make_error("7-Scenes sequence " + quoted(dir) + ": no such directory");
    if (!std::filesystem::is_directory(dir, ec))
        return make_error("7-Scenes sequence " + quoted(dir) + ": not a directory");

    SevenScenesSequence sequence;
    sequence.frames_dir = dir / "frames";
    if (std::filesystem::is_directory(sequence.frames_dir, ec)) sequence.frame_ids = find_frame_ids(sequence.frames_dir);
    if (sequence.frame_ids.empty()) {
        sequence.frames_dir = dir;
        sequence.frame_ids = find_frame_ids(dir);
    }
    if (sequence.frame_ids.empty())
        return make_error("7-Scenes sequence " + quoted(dir) + ": no frame-NNNNNN.depth.png in " +
                          quoted(dir / "frames") + " nor in the directory itself");

    const std::filesystem::path intrinsics_file = dir / "camera-intrinsics.txt";
    if (std::filesystem::exists(intrinsics_file, ec)) {
        auto intrinsics = read_intrinsics(intrinsics_file);
        if (!intrinsics) return intrinsics.error();
        sequence.intrinsics = *intrinsics;
    } else {
        // The values published for every 7-Scenes sequence (Kinect v1 depth camera).
        sequence.intrinsics.fx = sequence.intrinsics.fy = 585.0;
        sequence.intrinsics.cx = 320.0 + 0.5;
        sequence.intrinsics.cy = 240.0 + 0.5;
        sequence.intrinsics_defaulted = true;
    }

    const std::filesystem::path first = depth_path(sequence, sequence.frame_ids.front());
    auto depth = read_depth_png(first);
    if (!depth) return depth.error();
    sequence.intrinsics.width = depth->width;
    sequence.intrinsics.height = depth->height;
    return sequence;
}

Result<RgbdFrame> load_frame(const SevenScenesSequence& sequence, int frame_id, bool with_color) {
    const int width = sequence.intrinsics.width, height = sequence.intrinsics.height;
    RgbdFrame frame;
    frame.id = frame_id;

    const std::filesystem::path depth_file = depth_path(sequence, frame_id);
    auto depth = read_depth_png(depth_file);
    if (!depth) return depth.error();
    if (auto size = check_image_size(depth_file, *depth, width, height); !size) return size.error();
    frame.depth = std::move(*depth);

    if (with_color) {
        const std::filesystem::path color_file = color_path(sequence, frame_id);
        auto color = read_color(color_file);
        if (!color) return color.error();
        if (auto size = check_image_size(color_file, *color, width, height); !size) return size.error();
        frame.color = std::move(*color);
    }

    const std::filesystem::path pose_file = pose_path(sequence, frame_id);
    std::error_code ec;
    if (std::filesystem::exists(pose_file, ec)) {
        auto pose = read_pose_matrix(pose_file);
        if (!pose) return pose.error();
        frame.camera_to_world = *pose;
    }
    return frame;
}

}  // namespace headon::io
