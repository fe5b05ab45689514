// The reader of sequence.h: JSON through sequence_json.h, files checked here.
#include <fstream>
#include <sstream>
#include <system_error>

#include "engine/io/image_io.h"
#include "engine/io/image_probe.h"
#include "engine/io/image_write.h"
#include "engine/io/sequence.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::io {
namespace {

Result<std::string> read_text(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error(quoted(path) + ": no such file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(quoted(path) + ": cannot open for reading");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) return make_error(quoted(path) + ": read error");
    return text.str();
}

std::string frame_field(size_t index, const char* stream) {
    return "frames[" + std::to_string(index) + "]." + stream;
}

bool extension_is(const std::string& name, ImageFileKind kind) {
    std::string lower = name;
    for (char& c : lower) c = char(std::tolower(static_cast<unsigned char>(c)));
    switch (kind) {
        case ImageFileKind::png: return lower.ends_with(".png");
        case ImageFileKind::jpeg: return lower.ends_with(".jpg") || lower.ends_with(".jpeg");
        case ImageFileKind::exr: return lower.ends_with(".exr");
    }
    return false;
}

// The header of one frame file against its stream: kind matching the name, size, pixel format.
Result<void> check_header(const std::filesystem::path& path, const std::string& name, const std::string& field,
                          bool is_color, const SequenceInfo& info) {
    auto header = probe_image(path);
    if (!header) return make_error(header.error().reason + " (" + field + ")");
    const std::string at = quoted(path) + " (" + field + "): ";
    if (!extension_is(name, header->kind)) return make_error(at + "the file is " + header->describe() + ", its name says otherwise");
    bool format_ok = false;
    const char* expected = "";
    int width = 0, height = 0;
    if (is_color) {
        format_ok = header->kind != ImageFileKind::exr && header->bits == 8 && header->channels == 3 && !header->palette;
        expected = "8-bit RGB (pixel format rgb8)";
        width = info.color->width;
        height = info.color->height;
    } else if (info.depth->encoding == DepthEncoding::png_u16) {
        format_ok = header->kind == ImageFileKind::png && header->bits == 16 && header->channels == 1;
        expected = "16-bit grey PNG (pixel format u16)";
        width = info.depth->width;
        height = info.depth->height;
    } else {
        format_ok = header->kind == ImageFileKind::exr && header->channels == 1 && header->floating;
        expected = "EXR with one float32 channel (pixel format f32)";
        width = info.depth->width;
        height = info.depth->height;
    }
    if (!format_ok) return make_error(at + "unsupported pixel format: " + header->describe() + ", expected " + expected);
    if (header->width != width || header->height != height)
        return make_error(at + "is " + std::to_string(header->width) + "x" + std::to_string(header->height) +
                          ", the stream (sequence.json '" + (is_color ? "color" : "depth") + "') is " +
                          std::to_string(width) + "x" + std::to_string(height));
    return {};
}

Result<void> check_files(const Sequence& s, const SequenceOpenOptions& options) {
    for (size_t i = 0; i < s.frames.size(); ++i) {
        const SequenceFrameEntry& frame = s.frames[i];
        for (bool is_color : {true, false}) {
            const std::string& name = is_color ? frame.color_file : frame.depth_file;
            if (name.empty()) continue;
            const std::filesystem::path path = s.dir / name;
            const std::string field = frame_field(i, is_color ? "color" : "depth");
            std::error_code ec;
            if (!std::filesystem::is_regular_file(path, ec))
                return make_error(quoted(path) + " (" + field + " in " + quoted(s.dir / kSequenceJson) +
                                  "): missing frame file");
            if (options.check_image_headers)
                if (auto ok = check_header(path, name, field, is_color, s.info); !ok) return ok.error();
        }
    }
    return {};
}

}  // namespace

bool is_sequence_dir(const std::filesystem::path& dir) {
    std::error_code ec;
    return std::filesystem::is_regular_file(dir / kSequenceJson, ec);
}

Result<Sequence> open_sequence(const std::filesystem::path& dir, const SequenceOpenOptions& options) {
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return make_error("sequence " + quoted(dir) + ": no such directory");
    if (!std::filesystem::is_directory(dir, ec)) return make_error("sequence " + quoted(dir) + ": not a directory");
    const std::filesystem::path json_path = dir / kSequenceJson;
    if (!is_sequence_dir(dir))
        return make_error("sequence " + quoted(dir) + ": no " + quoted(json_path) +
                          " (not a sequence folder, or one whose writing never finished)");
    auto text = read_text(json_path);
    if (!text) return text.error();
    auto sequence = parse_sequence_json(*text, json_path);
    if (!sequence) return sequence.error();
    sequence->dir = dir;
    if (auto ok = check_files(*sequence, options); !ok) return ok.error();
    if (!sequence->groundtruth_file.empty()) {
        const std::filesystem::path gt_path = dir / sequence->groundtruth_file;
        auto gt_text = read_text(gt_path);
        if (!gt_text) return make_error(gt_text.error().reason + " (field 'groundtruth' of " + quoted(json_path) + ")");
        auto gt = parse_groundtruth_json(*gt_text, gt_path, sequence->frames.size(), sequence->info);
        if (!gt) return gt.error();
        sequence->groundtruth = std::move(*gt);
    }
    return sequence;
}

Result<SequenceFrame> read_frame(const Sequence& s, size_t index, const FrameParts& parts) {
    if (index >= s.frames.size())
        return make_error("sequence " + quoted(s.dir) + ": frame " + std::to_string(index) + " is out of range (" +
                          std::to_string(s.frames.size()) + " frames)");
    const SequenceFrameEntry& entry = s.frames[index];
    SequenceFrame frame;
    if (parts.color && s.info.color) {
        const std::filesystem::path path = s.dir / entry.color_file;
        // The header check refuses what read_color would silently convert (grey, RGBA, 16-bit).
        if (auto ok = check_header(path, entry.color_file, frame_field(index, "color"), true, s.info); !ok)
            return ok.error();
        auto color = read_color(path);
        if (!color) return color.error();
        if (auto ok = check_image_size(path, *color, s.info.color->width, s.info.color->height); !ok) return ok.error();
        frame.color = std::move(*color);
    }
    if (parts.depth && s.info.depth) {
        const std::filesystem::path path = s.dir / entry.depth_file;
        const int width = s.info.depth->width, height = s.info.depth->height;
        if (s.info.depth->encoding == DepthEncoding::png_u16) {
            auto depth = read_depth_png(path);
            if (!depth) return depth.error();
            if (auto ok = check_image_size(path, *depth, width, height); !ok) return ok.error();
            frame.depth_raw = std::move(*depth);
        } else {
            auto depth = read_exr_depth(path);
            if (!depth) return depth.error();
            if (auto ok = check_image_size(path, *depth, width, height); !ok) return ok.error();
            frame.depth_m = std::move(*depth);
        }
    }
    return frame;
}

const FrameGroundTruth& frame_groundtruth(const Sequence& s, size_t index) {
    static const FrameGroundTruth none;
    return index < s.groundtruth.size() ? s.groundtruth[index] : none;
}

}  // namespace headon::io
