#include "engine/capture/file_source.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "engine/capture/frame_queue.h"
#include "engine/capture/threaded_source.h"
#include "engine/io/image_io.h"
#include "engine/io/image_write.h"
#include "engine/io/import/importer.h"
#include "engine/io/sequence.h"
#include "engine/util/quoted.h"

namespace headon::capture {
namespace {

// One decoded frame of a file.
struct FileFrame {
    int64_t timestamp_us = 0;
    std::optional<int64_t> depth_timestamp_us;
    Image<glm::u8vec3> color;
    Image<uint16_t> depth;
};

// Where frames come from: a sequence folder read by index, or an importer (video, 7-Scenes, …)
// read in order. Both can restart for ?loop=1. The next frame's timestamp is known before its
// images are decoded, so real-time playback can wait first and decode when the frame is due, as a
// camera delivers a frame and then it is decoded.
class FrameReader {
public:
    virtual ~FrameReader() = default;
    // The next frame's timestamp (µs), nullopt at the end.
    virtual Result<std::optional<int64_t>> peek() = 0;
    // Decodes the frame peek() announced.
    virtual Result<FileFrame> read() = 0;
    virtual Result<void> restart() = 0;
};

// Depth in the stream's own units, or metres rounded to millimetres (EXR).
Image<uint16_t> metres_to_mm(const Image<float>& metres) {
    Image<uint16_t> mm(metres.width, metres.height);
    for (size_t i = 0; i < mm.pixels.size(); ++i) {
        const double v = std::round(double(metres.pixels[i]) * 1000.0);
        mm.pixels[i] = std::isfinite(v) && v > 0 && v <= 65535 ? uint16_t(v) : uint16_t(0);
    }
    return mm;
}

class SequenceReader final : public FrameReader {
public:
    SequenceReader(io::Sequence sequence, size_t limit) : m_sequence(std::move(sequence)), m_limit(limit) {}
    Result<std::optional<int64_t>> peek() override {
        if (m_index >= std::min(m_limit, m_sequence.frames.size())) return std::optional<int64_t>();
        return std::optional<int64_t>(m_sequence.frames[m_index].timestamp_us);
    }
    Result<FileFrame> read() override {
        auto frame = io::read_frame(m_sequence, m_index);
        if (!frame) return frame.error();
        const io::SequenceFrameEntry& entry = m_sequence.frames[m_index++];
        FileFrame out;
        out.timestamp_us = entry.timestamp_us;
        out.depth_timestamp_us = entry.depth_timestamp_us;
        out.color = std::move(frame->color);
        out.depth = m_sequence.info.depth && m_sequence.info.depth->encoding == io::DepthEncoding::exr_f32
                        ? metres_to_mm(frame->depth_m)
                        : std::move(frame->depth_raw);
        return out;
    }
    Result<void> restart() override {
        m_index = 0;
        return {};
    }

private:
    io::Sequence m_sequence;
    size_t m_limit;
    size_t m_index = 0;
};

class ImporterReader final : public FrameReader {
public:
    ImporterReader(std::string kind, std::filesystem::path path, io::ImportOptions options,
                   std::unique_ptr<io::Importer> importer)
        : m_kind(std::move(kind)), m_path(std::move(path)), m_options(options), m_importer(std::move(importer)) {}
    Result<std::optional<int64_t>> peek() override {
        if (!m_pending) {
            auto frame = m_importer->next();  // file names (or decoded video pixels) and the timestamp
            if (!frame) return frame.error();
            if (!*frame) return std::optional<int64_t>();
            m_pending = std::move(**frame);
        }
        return std::optional<int64_t>(m_pending->timestamp_us);
    }
    Result<FileFrame> read() override {
        io::WriterFrame f = std::move(*m_pending);
        m_pending.reset();
        FileFrame out;
        out.timestamp_us = f.timestamp_us;
        out.depth_timestamp_us = f.depth_timestamp_us;
        if (auto* path = std::get_if<std::filesystem::path>(&f.color)) {
            auto image = io::read_color(*path);
            if (!image) return image.error();
            out.color = std::move(*image);
        } else if (auto* image = std::get_if<Image<glm::u8vec3>>(&f.color)) {
            out.color = std::move(*image);
        }
        if (auto* path = std::get_if<std::filesystem::path>(&f.depth)) {
            if (path->extension() == ".exr") {
                auto metres = io::read_exr_depth(*path);
                if (!metres) return metres.error();
                out.depth = metres_to_mm(*metres);
            } else {
                auto raw = io::read_depth_png(*path);
                if (!raw) return raw.error();
                out.depth = std::move(*raw);
            }
        } else if (auto* raw = std::get_if<Image<uint16_t>>(&f.depth)) {
            out.depth = std::move(*raw);
        } else if (auto* metres = std::get_if<Image<float>>(&f.depth)) {
            out.depth = metres_to_mm(*metres);
        }
        return out;
    }
    Result<void> restart() override {
        m_pending.reset();
        auto importer = io::open_importer(m_kind, m_path, m_options);
        if (!importer) return importer.error();
        m_importer = std::move(*importer);
        return {};
    }

private:
    std::string m_kind;
    std::filesystem::path m_path;
    io::ImportOptions m_options;
    std::unique_ptr<io::Importer> m_importer;
    std::optional<io::WriterFrame> m_pending;
};

class FileSource final : public ThreadedSource {
public:
    FileSource(SourceInfo info, std::unique_ptr<FrameReader> reader, bool realtime, bool loop, int64_t period_us)
        : ThreadedSource(std::move(info)), m_reader(std::move(reader)), m_realtime(realtime), m_loop(loop), m_period_us(period_us) {}
    ~FileSource() override { stop(); }

private:
    void run() override {
        int64_t first_ts = 0, start_wall = 0, loop_offset = 0, last_ts = 0;
        bool first = true;
        uint64_t sequence = 0;
        for (;;) {
            if (stopping()) return;
            auto next_ts = m_reader->peek();
            if (!next_ts) return finish(SourceState::failed, info().spec + ": " + next_ts.error().reason);
            if (!*next_ts) {
                if (!m_loop || first) return finish(SourceState::ended, info().spec + ": end of file after " +
                                                                      std::to_string(sequence) + " frames");
                if (auto ok = m_reader->restart(); !ok) return finish(SourceState::failed, info().spec + ": " + ok.error().reason);
                loop_offset += last_ts - first_ts + m_period_us;
                first = true;
                continue;
            }
            if (first && loop_offset == 0) first_ts = **next_ts;
            if (start_wall == 0) start_wall = steady_now_us();
            first = false;
            const int64_t ts = **next_ts + loop_offset;
            last_ts = **next_ts;
            int64_t arrival = steady_now_us();
            if (m_realtime) {
                // When a camera would have delivered it; reading and decoding happen after that.
                arrival = start_wall + (ts - first_ts);
                if (!sleep_until(std::chrono::steady_clock::time_point(std::chrono::microseconds(arrival)))) return;
            }
            auto frame = m_reader->read();
            if (!frame) return finish(SourceState::failed, info().spec + ": " + frame.error().reason);
            FileFrame& f = *frame;
            const bool wait = !m_realtime;
            if (!f.color.empty()) {
                ColorFrame c{.timestamp_us = ts, .arrival_us = arrival, .sequence = sequence, .rgb = std::move(f.color)};
                if (!queue().push_color(std::move(c), wait)) return;
            }
            if (!f.depth.empty()) {
                const int64_t dts = f.depth_timestamp_us ? *f.depth_timestamp_us + loop_offset : ts;
                DepthFrame d{.timestamp_us = dts, .arrival_us = arrival, .sequence = sequence, .depth = std::move(f.depth)};
                if (!queue().push_depth(std::move(d), wait)) return;
            }
            ++sequence;
            update_status([&](SourceStatus& s) {
                s.color_frames += info().has_color;
                s.depth_frames += info().has_depth;
            });
        }
    }

    std::unique_ptr<FrameReader> m_reader;
    bool m_realtime, m_loop;
    int64_t m_period_us;
};

}  // namespace

Result<std::unique_ptr<CaptureSource>> open_file_source(const SourceSpec& spec) {
    if (auto ok = check_known_options(spec, {"pace", "loop", "frames", "from"}); !ok) return ok.error();
    const std::string text = spec.kind + ":" + spec.location;
    const std::string pace = spec.options.count("pace") ? spec.options.at("pace") : "realtime";
    if (pace != "realtime" && pace != "fast")
        return make_error(text + ": option pace=" + pace + " is not realtime or fast");
    auto loop = int_option(spec, "loop", 0, 0, 1);
    if (!loop) return loop.error();
    auto frames = int_option(spec, "frames", 0, 0, 100'000'000);
    if (!frames) return frames.error();
    const std::filesystem::path path = spec.location;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return make_error(text + ": no such file or folder " + quoted(path));

    SourceInfo info;
    info.spec = spec.kind + ":" + spec.location;
    for (const auto& [k, v] : spec.options) info.spec += (k == spec.options.begin()->first ? "?" : "&") + k + "=" + v;
    std::unique_ptr<FrameReader> reader;
    io::SequenceInfo seq_info;
    size_t count = 0;
    int64_t first_ts = 0, last_ts = 0, max_gap = 0;
    std::string from = spec.options.count("from") ? spec.options.at("from") : "";
    if (from.empty()) from = io::is_sequence_dir(path) ? "sequence" : std::filesystem::is_directory(path, ec) ? "7scenes" : "video";
    if (from == "sequence") {
        auto sequence = io::open_sequence(path);
        if (!sequence) return make_error(text + ": " + sequence.error().reason);
        seq_info = sequence->info;
        count = *frames ? std::min(size_t(*frames), sequence->frames.size()) : sequence->frames.size();
        first_ts = sequence->frames.front().timestamp_us;
        last_ts = sequence->frames[count - 1].timestamp_us;
        for (const auto& f : sequence->frames)
            if (f.depth_timestamp_us) max_gap = std::max(max_gap, std::abs(*f.depth_timestamp_us - f.timestamp_us));
        info.notes = "sequence folder " + quoted(path);
        reader = std::make_unique<SequenceReader>(std::move(*sequence), count);
    } else {
        io::ImportOptions options;
        if (*frames) options.max_frames = size_t(*frames);
        auto importer = io::open_importer(from, path, options);
        if (!importer) return make_error(text + ": " + importer.error().reason);
        seq_info = (*importer)->info();
        count = (*importer)->frame_count();
        info.notes = from + " " + quoted(path) + " read through the importer of `headon convert --from " + from + "`";
        reader = std::make_unique<ImporterReader>(from, path, options, std::move(*importer));
    }
    info.sensor = seq_info.sensor.empty() ? "file" : seq_info.sensor;
    if (seq_info.color) {
        info.has_color = true;
        info.color_width = seq_info.color->width;
        info.color_height = seq_info.color->height;
        if (seq_info.color->calibration) info.color_intrinsics = seq_info.color->calibration->pinhole;
    }
    if (seq_info.depth) {
        info.has_depth = true;
        info.depth_width = seq_info.depth->width;
        info.depth_height = seq_info.depth->height;
        const bool exr = seq_info.depth->encoding == io::DepthEncoding::exr_f32;
        info.depth_unit_m = exr ? 0.001 : seq_info.depth->unit_m;
        if (exr) info.notes += "; float metres handed out as millimetres, rounded";
        if (seq_info.depth->calibration) info.depth_intrinsics = seq_info.depth->calibration->pinhole;
    }
    info.depth_to_color = seq_info.depth_to_color;
    // Frame rate from the timestamps (the nominal rate when there is one frame).
    info.nominal_fps = count > 1 && last_ts > first_ts ? 1e6 * double(count - 1) / double(last_ts - first_ts) : 30.0;
    const auto period_us = int64_t(std::llround(1e6 / info.nominal_fps));
    info.pair_gap_us = std::max<int64_t>(period_us / 2, max_gap + 1);
    return std::unique_ptr<CaptureSource>(
        std::make_unique<FileSource>(std::move(info), std::move(reader), pace == "realtime", *loop == 1, period_us));
}

}  // namespace headon::capture
