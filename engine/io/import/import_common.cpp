#include "engine/io/import/import_common.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "engine/io/image_probe.h"

namespace headon::io::import {

ListImporter::ListImporter(SequenceInfo info, std::vector<WriterFrame> frames, std::vector<std::string> notes,
                           const ImportOptions& options)
    : m_info(std::move(info)), m_frames(std::move(frames)) {
    m_notes = std::move(notes);
    if (options.max_frames && *options.max_frames < m_frames.size()) {
        m_notes.push_back("kept the first " + std::to_string(*options.max_frames) + " of " +
                          std::to_string(m_frames.size()) + " frames (--max-frames)");
        m_frames.resize(*options.max_frames);
    }
}

Result<std::optional<WriterFrame>> ListImporter::next() {
    if (m_next >= m_frames.size()) return std::optional<WriterFrame>();
    return std::optional<WriterFrame>(m_frames[m_next++]);  // a copy: paths and poses are cheap
}

CameraCalibration integer_centre_calibration(double fx, double fy, double cx, double cy, int width, int height) {
    CameraCalibration c;
    c.pinhole.fx = fx;
    c.pinhole.fy = fy;
    c.pinhole.cx = cx + 0.5;
    c.pinhole.cy = cy + 0.5;
    c.pinhole.width = width;
    c.pinhole.height = height;
    return c;
}

void apply_color_override(SequenceInfo& info, const ImportOptions& options, std::vector<std::string>& notes) {
    if (!options.color_intrinsics || !info.color) return;
    const auto& k = *options.color_intrinsics;
    info.color->calibration = integer_centre_calibration(k[0], k[1], k[2], k[3], info.color->width, info.color->height);
    notes.push_back("colour intrinsics from --color-intrinsics");
}

std::vector<std::filesystem::path> list_files(const std::filesystem::path& dir, const std::vector<std::string>& extensions) {
    std::vector<std::filesystem::path> files;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        if (!it->is_regular_file(ec)) continue;
        std::string ext = it->path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    return files;
}

std::string format_number(double value) {
    char text[32];
    std::snprintf(text, sizeof(text), "%g", value);
    return text;
}

int64_t nominal_timestamp_us(int64_t index, double fps) { return std::llround(double(index) * 1e6 / fps); }

Result<void> stream_size_from(const std::filesystem::path& file, int& width, int& height) {
    auto header = probe_image(file);
    if (!header) return header.error();
    width = header->width;
    height = header->height;
    return {};
}

}  // namespace headon::io::import
