#pragma once
// TUM RGB-D trajectory files: one pose per line, "timestamp tx ty tz qx qy qz qw", camera-to-world
// (the camera's optical centre and orientation in the world), metres; lines starting with '#' and
// blank lines are comments. Used for the benchmark's groundtruth.txt and for the trajectories
// HeadOn writes, so that the TUM tools (evaluate_ate.py, evaluate_rpe.py) read ours unchanged.
#include <filesystem>
#include <optional>
#include <vector>

#include <glm/ext/matrix_double4x4.hpp>
#include <glm/ext/quaternion_double.hpp>
#include <glm/ext/vector_double3.hpp>

#include "engine/util/result.h"

namespace headon::io {

struct TumPose {
    double timestamp = 0;      // seconds
    glm::dvec3 translation{0};
    glm::dquat rotation{1, 0, 0, 0};  // unit quaternion; GLM's constructor order is (w, x, y, z)
};

// Rigid 4×4 camera-to-world (GLM column-major: translation in m[3]) ↔ TUM pose.
glm::dmat4 to_matrix(const TumPose& pose);
// The rotation block must be orthonormal; the quaternion is normalised with qw ≥ 0.
TumPose to_tum_pose(double timestamp, const glm::dmat4& camera_to_world);

// Writes atomically: PATH.tmp is written and closed, then renamed over PATH, so a crash or a full
// disk never leaves a half-written trajectory. Numbers are written in the shortest form that reads
// back to the same double. Errors name the path (e.g. a folder that does not exist).
Result<void> write_tum_trajectory(const std::filesystem::path& path, const std::vector<TumPose>& poses);

// Reads every pose line. Errors name the file and the line: a line without exactly 8 numbers, a token
// that is not a finite number, a quaternion whose norm is not 1 to within 1e-2 (files round to 4
// decimals, so quaternions are normalised on read; a far-off norm means a garbled line).
Result<std::vector<TumPose>> read_tum_trajectory(const std::filesystem::path& path);

// A trajectory written for some of a sequence's frames (a proxy's poses, `headon reconstruct`)
// matched back to them: per frame time (µs), the pose whose time lies within 0.5 ms of it, or
// nullopt. 0.5 ms: the file's time is the frame's to the microsecond; frames are ≥ 4 ms apart.
std::vector<std::optional<TumPose>> poses_at_times(const std::vector<TumPose>& poses, const std::vector<int64_t>& times_us);

}  // namespace headon::io
