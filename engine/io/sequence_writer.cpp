#include "engine/io/sequence_writer.h"

#include <unistd.h>

#include <cstdio>
#include <random>
#include <system_error>

#include "engine/io/atomic_file.h"
#include "engine/io/image_probe.h"
#include "engine/io/image_write.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::io {
namespace {

std::string frame_name(size_t index) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", index);
    return name;
}

// DIR may be replaced only when it is absent, empty, or a sequence folder.
Result<void> check_target(const std::filesystem::path& dir, bool overwrite) {
    std::error_code ec;
    if (!std::filesystem::exists(dir, ec)) return {};
    if (!overwrite) return make_error("output " + quoted(dir) + " exists (pass --overwrite to replace a sequence folder)");
    if (!std::filesystem::is_directory(dir, ec)) return make_error("output " + quoted(dir) + " exists and is not a folder");
    if (std::filesystem::is_empty(dir, ec) || std::filesystem::is_regular_file(dir / kSequenceJson, ec)) return {};
    return make_error("output " + quoted(dir) + " exists and is not a sequence folder (no " + kSequenceJson +
                      "); refusing to replace it");
}

std::filesystem::path sibling(const std::filesystem::path& dir, const char* tag) {
    const std::string name = "." + dir.filename().string() + "." + tag + "-" + std::to_string(::getpid()) + "-" +
                             std::to_string(std::random_device{}());
    return dir.parent_path() / name;
}

Result<void> copy_into(const std::filesystem::path& from, const std::filesystem::path& to) {
    std::error_code ec;
    std::filesystem::copy_file(from, to, std::filesystem::copy_options::overwrite_existing, ec);
    if (ec) return make_error("cannot copy " + quoted(from) + " to " + quoted(to) + ": " + ec.message());
    return {};
}

}  // namespace

Result<SequenceWriter> SequenceWriter::create(const std::filesystem::path& dir_in, SequenceInfo info,
                                              const SequenceWriterOptions& options) {
    // A trailing slash would make filename() empty and the partial folder land inside DIR.
    std::filesystem::path dir = dir_in.lexically_normal();
    if (dir.filename().empty()) dir = dir.parent_path();
    if (dir.empty()) return make_error("output folder name is empty");
    if (auto ok = validate_sequence_info(info, dir / kSequenceJson); !ok) return ok.error();
    if (auto ok = check_target(dir, options.overwrite); !ok) return ok.error();
    std::error_code ec;
    const std::filesystem::path parent = dir.parent_path().empty() ? "." : dir.parent_path();
    std::filesystem::create_directories(parent, ec);
    if (ec) return make_error("cannot create " + quoted(parent) + ": " + ec.message());

    SequenceWriter writer;
    writer.m_target = dir;
    writer.m_options = options;
    writer.m_sequence.info = std::move(info);
    writer.m_sequence.dir = sibling(dir, "partial");
    for (const char* sub : {"", "color", "depth", "groundtruth"}) {
        std::filesystem::create_directories(writer.m_sequence.dir / sub, ec);
        if (ec) {
            const std::string reason = ec.message();  // before remove_all reuses ec
            std::filesystem::remove_all(writer.m_sequence.dir, ec);
            return make_error("cannot create " + quoted(writer.m_sequence.dir / sub) + ": " + reason);
        }
    }
    writer.m_active = true;
    return writer;
}

SequenceWriter::SequenceWriter(SequenceWriter&& other) noexcept
    : m_target(std::move(other.m_target)),
      m_options(other.m_options),
      m_sequence(std::move(other.m_sequence)),
      m_active(other.m_active) {
    other.m_active = false;
}

SequenceWriter& SequenceWriter::operator=(SequenceWriter&& other) noexcept {
    if (this != &other) {
        discard();
        m_target = std::move(other.m_target);
        m_options = other.m_options;
        m_sequence = std::move(other.m_sequence);
        m_active = other.m_active;
        other.m_active = false;
    }
    return *this;
}

SequenceWriter::~SequenceWriter() { discard(); }

void SequenceWriter::discard() {
    if (!m_active) return;
    std::error_code ec;
    std::filesystem::remove_all(m_sequence.dir, ec);
    m_active = false;
}

Result<void> SequenceWriter::add_frame(WriterFrame frame) {
    if (!m_active) return make_error("sequence writer for " + quoted(m_target) + " is finished or failed");
    const size_t index = m_sequence.frames.size();
    const std::string at = "frame " + std::to_string(index) + " of " + quoted(m_target) + ": ";
    if (index > 0 && frame.timestamp_us <= m_sequence.frames.back().timestamp_us)
        return make_error(at + "timestamp_us " + std::to_string(frame.timestamp_us) +
                          " is not greater than the previous frame's " +
                          std::to_string(m_sequence.frames.back().timestamp_us));
    if (frame.groundtruth.camera_to_world)
        if (std::string problem = rigid_transform_problem(*frame.groundtruth.camera_to_world); !problem.empty())
            return make_error(at + "groundtruth camera_to_world: " + problem);
    if (frame.groundtruth.head_pose && frame.groundtruth.head_pose->head_to_camera)
        if (std::string problem = rigid_transform_problem(*frame.groundtruth.head_pose->head_to_camera); !problem.empty())
            return make_error(at + "groundtruth head_pose.head_to_camera: " + problem);

    const SequenceInfo& info = m_sequence.info;
    SequenceFrameEntry entry;
    entry.timestamp_us = frame.timestamp_us;
    entry.depth_timestamp_us = frame.depth_timestamp_us;
    const std::string stem = frame_name(index);

    // Colour.
    const bool has_color = !std::holds_alternative<std::monostate>(frame.color);
    if (has_color != bool(info.color))
        return make_error(at + (info.color ? "no colour image for the colour stream" : "a colour image, but the sequence has no colour stream"));
    if (auto* file = std::get_if<std::filesystem::path>(&frame.color)) {
        auto header = probe_image(*file);
        if (!header) return make_error(at + header.error().reason);
        if (header->kind == ImageFileKind::exr || header->bits != 8 || header->channels != 3 || header->palette)
            return make_error(at + "colour " + quoted(*file) + ": unsupported pixel format " + header->describe() +
                              " (8-bit RGB PNG or JPEG is copied; decode and pass pixels to convert others)");
        if (header->width != info.color->width || header->height != info.color->height)
            return make_error(at + "colour " + quoted(*file) + " is " + std::to_string(header->width) + "x" +
                              std::to_string(header->height) + ", the colour stream is " +
                              std::to_string(info.color->width) + "x" + std::to_string(info.color->height));
        entry.color_file = "color/" + stem + (header->kind == ImageFileKind::jpeg ? ".jpg" : ".png");
        if (auto ok = copy_into(*file, m_sequence.dir / entry.color_file); !ok) return make_error(at + ok.error().reason);
    } else if (auto* image = std::get_if<Image<glm::u8vec3>>(&frame.color)) {
        if (image->width != info.color->width || image->height != info.color->height)
            return make_error(at + "colour image is " + std::to_string(image->width) + "x" + std::to_string(image->height) +
                              ", the colour stream is " + std::to_string(info.color->width) + "x" +
                              std::to_string(info.color->height));
        entry.color_file = "color/" + stem + ".png";
        if (auto ok = write_png_rgb(m_sequence.dir / entry.color_file, *image); !ok) return make_error(at + ok.error().reason);
    }

    // Depth.
    const bool has_depth = !std::holds_alternative<std::monostate>(frame.depth);
    if (has_depth != bool(info.depth))
        return make_error(at + (info.depth ? "no depth image for the depth stream" : "a depth image, but the sequence has no depth stream"));
    if (info.depth) {
        const bool exr = info.depth->encoding == DepthEncoding::exr_f32;
        const int width = info.depth->width, height = info.depth->height;
        entry.depth_file = "depth/" + stem + (exr ? ".exr" : ".png");
        const std::filesystem::path out = m_sequence.dir / entry.depth_file;
        auto size_error = [&](const std::string& what, int w, int h) {
            return make_error(at + what + " is " + std::to_string(w) + "x" + std::to_string(h) + ", the depth stream is " +
                              std::to_string(width) + "x" + std::to_string(height));
        };
        if (auto* file = std::get_if<std::filesystem::path>(&frame.depth)) {
            auto header = probe_image(*file);
            if (!header) return make_error(at + header.error().reason);
            const bool format_ok = exr ? (header->kind == ImageFileKind::exr && header->channels == 1 && header->floating)
                                       : (header->kind == ImageFileKind::png && header->bits == 16 && header->channels == 1);
            if (!format_ok)
                return make_error(at + "depth " + quoted(*file) + ": unsupported pixel format " + header->describe() +
                                  (exr ? " (expected an EXR with one float32 channel)" : " (expected a 16-bit grey PNG)"));
            if (header->width != width || header->height != height)
                return size_error("depth " + quoted(*file), header->width, header->height);
            if (auto ok = copy_into(*file, out); !ok) return make_error(at + ok.error().reason);
        } else if (auto* raw = std::get_if<Image<uint16_t>>(&frame.depth)) {
            if (exr) return make_error(at + "uint16 depth given for a stream of pixel format f32 (metres)");
            if (raw->width != width || raw->height != height) return size_error("depth image", raw->width, raw->height);
            if (auto ok = write_png_u16(out, *raw); !ok) return make_error(at + ok.error().reason);
        } else if (auto* metres = std::get_if<Image<float>>(&frame.depth)) {
            if (!exr) return make_error(at + "float depth given for a stream of pixel format u16");
            if (metres->width != width || metres->height != height)
                return size_error("depth image", metres->width, metres->height);
            if (auto ok = write_exr_depth(out, *metres); !ok) return make_error(at + ok.error().reason);
        }
    }

    m_sequence.frames.push_back(std::move(entry));
    m_sequence.groundtruth.push_back(std::move(frame.groundtruth));
    return {};
}

Result<void> SequenceWriter::finish() {
    if (!m_active) return make_error("sequence writer for " + quoted(m_target) + " is finished or failed");
    if (m_sequence.frames.empty()) return make_error("sequence " + quoted(m_target) + ": no frames were added");
    bool any_groundtruth = false;
    for (const FrameGroundTruth& gt : m_sequence.groundtruth) any_groundtruth = any_groundtruth || !gt.empty();
    std::error_code ec;
    m_sequence.groundtruth_file.clear();
    if (any_groundtruth) {
        m_sequence.groundtruth_file = kGroundTruthJson;
        const auto path = m_sequence.dir / kGroundTruthJson;
        if (auto ok = write_file_atomic(path, groundtruth_json_text(m_sequence.info, m_sequence.groundtruth)); !ok)
            return ok.error();
    } else {
        std::filesystem::remove(m_sequence.dir / "groundtruth", ec);  // empty: no ground truth at all
    }
    // Last file of the folder: until it exists the folder is not a sequence.
    if (auto ok = write_file_atomic(m_sequence.dir / kSequenceJson, sequence_json_text(m_sequence, any_groundtruth)); !ok)
        return ok.error();
    if (auto reread = open_sequence(m_sequence.dir); !reread)
        return make_error("sequence " + quoted(m_target) + " was written but does not read back: " + reread.error().reason);

    if (auto ok = check_target(m_target, m_options.overwrite); !ok) return ok.error();  // may have changed meanwhile
    std::filesystem::path old;
    if (std::filesystem::exists(m_target, ec)) {
        old = sibling(m_target, "old");
        std::filesystem::rename(m_target, old, ec);
        if (ec) return make_error("cannot move the old " + quoted(m_target) + " aside: " + ec.message());
    }
    std::filesystem::rename(m_sequence.dir, m_target, ec);
    if (ec) {
        std::error_code ignored;
        if (!old.empty()) std::filesystem::rename(old, m_target, ignored);
        return make_error("cannot rename " + quoted(m_sequence.dir) + " to " + quoted(m_target) + ": " + ec.message());
    }
    m_active = false;
    m_sequence.dir = m_target;
    if (!old.empty()) std::filesystem::remove_all(old, ec);
    return {};
}

}  // namespace headon::io
