#pragma once
// Hand-labelled landmark files, read into the engine's pixel convention (face_landmarks.h).
//
// .pts (iBUG 300-W / menpo): "version: 1", "n_points: 68", "{", 68 lines "x y", "}". The
// coordinates are 1-based (Matlab: the first pixel's centre is (1, 1)) — the convention menpo's
// importer assumes when it subtracts 1 — so engine = pts − 0.5.
// .ljson (menpo LJSON v3): groups.<group>.landmarks.points as [y, x] pairs, 0-based (the first
// pixel's centre is (0, 0)), so engine = (x, y) + 0.5.
//
// Errors name the file and, for .pts, the line: a missing file, a bad header, a point count other
// than 68, a line that is not two finite numbers, a missing "}" or anything after it.
#include <filesystem>
#include <string>

#include "compute/landmarks/face_landmarks.h"
#include "engine/util/result.h"

namespace headon::landmarks {

Result<LandmarkPoints> read_pts(const std::filesystem::path& path);
// `group` empty: the file's only group, or "LJSON" when there are several.
Result<LandmarkPoints> read_ljson(const std::filesystem::path& path, const std::string& group = {});
// By extension: .pts or .ljson.
Result<LandmarkPoints> read_landmark_file(const std::filesystem::path& path);

// Writes a .pts that read_pts reads back to the same points (to 1e-6 px).
Result<void> write_pts(const std::filesystem::path& path, const LandmarkPoints& points);

}  // namespace headon::landmarks
