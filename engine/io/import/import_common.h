#pragma once
// Pieces every importer shares: a frame list handed out in order, text files of numbers, the
// integer-centre → +0.5 intrinsics conversion, nominal timestamps.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/import/importer.h"
#include "engine/io/number_lines.h"
#include "engine/util/quoted.h"

namespace headon::io::import {

// An importer whose frames are known up front (file paths, cheap to hold); max_frames applied here.
class ListImporter : public Importer {
public:
    ListImporter(SequenceInfo info, std::vector<WriterFrame> frames, std::vector<std::string> notes,
                 const ImportOptions& options);
    const SequenceInfo& info() const override { return m_info; }
    size_t frame_count() const override { return m_frames.size(); }
    Result<std::optional<WriterFrame>> next() override;

private:
    SequenceInfo m_info;
    std::vector<WriterFrame> m_frames;
    size_t m_next = 0;
};

// Pinhole from a K whose pixel centres are at integer coordinates (OpenCV, Open3D, TUM, 7-Scenes,
// Biwi): cx, cy + 0.5, the engine's convention (camera.h).
CameraCalibration integer_centre_calibration(double fx, double fy, double cx, double cy, int width, int height);

// Applies ImportOptions::color_intrinsics to the colour stream (if there is one).
void apply_color_override(SequenceInfo& info, const ImportOptions& options, std::vector<std::string>& notes);

// Files of `dir` whose extension (lower-cased) is one of `extensions`, sorted by name.
std::vector<std::filesystem::path> list_files(const std::filesystem::path& dir, const std::vector<std::string>& extensions);

// A number for messages, shortest of %g ("0.02", "29.97").
std::string format_number(double value);

// Frame `index` at a nominal rate, in whole microseconds.
int64_t nominal_timestamp_us(int64_t index, double fps);

// The stream size from a frame file's header; errors name the file.
Result<void> stream_size_from(const std::filesystem::path& file, int& width, int& height);

}  // namespace headon::io::import
