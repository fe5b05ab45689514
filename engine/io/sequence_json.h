#pragma once
// sequence.json and groundtruth.json ↔ the structs of sequence.h. Only the text is handled here
// (no file is opened), so the reader and the writer share one schema and one set of checks.
// Every error names the file and the field, e.g.
//   'seq/sequence.json': field 'frames[3].timestamp_us': 100 is not greater than the previous frame's 200
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/sequence.h"

namespace headon::io {

// The header fields and the frame list, without looking at the files. `path` is for messages.
// The frame list may be empty only when `allow_no_frames` (the writer checks a header alone).
Result<Sequence> parse_sequence_json(const std::string& text, const std::filesystem::path& path,
                                     bool allow_no_frames = false);

// groundtruth.json: one entry per frame (frame_count of them); the description goes to `info`.
Result<std::vector<FrameGroundTruth>> parse_groundtruth_json(const std::string& text, const std::filesystem::path& path,
                                                             size_t frame_count, SequenceInfo& info);

// Serialisation, keys in a fixed order and one frame per line so the files diff well. Numbers are
// written in the shortest form that reads back to the same double.
std::string sequence_json_text(const Sequence& sequence, bool with_groundtruth);
std::string groundtruth_json_text(const SequenceInfo& info, const std::vector<FrameGroundTruth>& groundtruth);

// The header checks of parse_sequence_json applied to `info` (what the writer is given).
Result<void> validate_sequence_info(const SequenceInfo& info, const std::filesystem::path& path);

// A rigid transform: finite, last row 0 0 0 1, rotation orthonormal to 1e-3 with determinant +1
// (7-Scenes' float poses are off by ~1e-4). Empty string when it is, else what is wrong.
std::string rigid_transform_problem(const glm::dmat4& m);

// A 4×4 transform as 4 rows of 4 numbers (row-major, as one reads a matrix), the layout of every
// matrix in these files, extras such as the studio's torso_pose included. Parsing checks the layout
// and rigid_transform_problem; errors name `file` and `field`.
nlohmann::json rigid_rows_json(const glm::dmat4& m);
Result<glm::dmat4> parse_rigid_rows(const nlohmann::json& rows, const std::filesystem::path& file,
                                    const std::string& field);

}  // namespace headon::io
