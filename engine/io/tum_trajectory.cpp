#include "engine/io/tum_trajectory.h"

#include "engine/io/atomic_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

#include <glm/ext/matrix_double3x3.hpp>
#include <glm/gtc/quaternion.hpp>

#include "engine/util/quoted.h"

namespace headon::io {
namespace {

void append_number(std::string& out, double value) {
    char buffer[64];
    const auto [end, err] = std::to_chars(buffer, buffer + sizeof(buffer), value);  // shortest round trip
    out.append(buffer, err == std::errc() ? end : buffer);
}

}  // namespace

glm::dmat4 to_matrix(const TumPose& pose) {
    glm::dmat4 m(glm::mat3_cast(glm::normalize(pose.rotation)));
    m[3] = glm::dvec4(pose.translation, 1.0);
    return m;
}

TumPose to_tum_pose(double timestamp, const glm::dmat4& camera_to_world) {
    TumPose pose;
    pose.timestamp = timestamp;
    pose.translation = glm::dvec3(camera_to_world[3]);
    glm::dquat q = glm::normalize(glm::quat_cast(glm::dmat3(camera_to_world)));
    if (q.w < 0) q = -q;  // q and −q are the same rotation; one sign makes files comparable by eye
    pose.rotation = q;
    return pose;
}

Result<void> write_tum_trajectory(const std::filesystem::path& path, const std::vector<TumPose>& poses) {
    std::string text = "# timestamp tx ty tz qx qy qz qw (camera-to-world, metres)\n";
    for (const TumPose& p : poses) {
        const double values[8] = {p.timestamp,  p.translation.x, p.translation.y, p.translation.z,
                                  p.rotation.x, p.rotation.y,    p.rotation.z,    p.rotation.w};
        for (int i = 0; i < 8; ++i) {
            if (i) text += ' ';
            append_number(text, values[i]);
        }
        text += '\n';
    }

    if (auto ok = write_file_atomic(path, text); !ok) return make_error("trajectory: " + ok.error().reason);
    return {};
}

Result<std::vector<TumPose>> read_tum_trajectory(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("trajectory " + quoted(path) + ": no such file");
    std::ifstream in(path);
    if (!in) return make_error("trajectory " + quoted(path) + ": cannot open for reading");

    std::vector<TumPose> poses;
    std::string line;
    for (int line_number = 1; std::getline(in, line); ++line_number) {
        const size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        const std::string where = "trajectory " + quoted(path) + ", line " + std::to_string(line_number);

        std::istringstream tokens(line);
        std::string token;
        double v[8];
        int count = 0;
        while (tokens >> token) {
            double value = 0;
            const char* end = token.data() + token.size();
            const auto [ptr, err] = std::from_chars(token.data(), end, value);
            if (err != std::errc() || ptr != end || !std::isfinite(value))
                return make_error(where + ": '" + token + "' is not a finite number");
            if (count < 8) v[count] = value;
            ++count;
        }
        if (count != 8)
            return make_error(where + ": expected 8 numbers (timestamp tx ty tz qx qy qz qw), found " +
                              std::to_string(count));
        const glm::dquat q(v[7], v[4], v[5], v[6]);  // (w, x, y, z)
        const double norm = glm::length(q);
        if (std::abs(norm - 1.0) > 1e-2)
            return make_error(where + ": quaternion norm is " + std::to_string(norm) + ", not 1");
        poses.push_back(TumPose{v[0], glm::dvec3(v[1], v[2], v[3]), q / norm});
    }
    if (in.bad()) return make_error("trajectory " + quoted(path) + ": read error");
    return poses;
}

std::vector<std::optional<TumPose>> poses_at_times(const std::vector<TumPose>& poses, const std::vector<int64_t>& times_us) {
    std::vector<std::optional<TumPose>> out(times_us.size());
    for (size_t f = 0; f < times_us.size(); ++f)
        for (const TumPose& pose : poses)
            if (std::abs(pose.timestamp - double(times_us[f]) * 1e-6) <= 0.5e-3) out[f] = pose;
    return out;
}

}  // namespace headon::io
