#include "engine/io/rgbd_source.h"

#include <cmath>

#include "engine/io/sequence.h"
#include "engine/io/seven_scenes.h"
#include "engine/util/quoted.h"

namespace headon::io {
namespace {

class SevenScenesSource final : public RgbdSource {
public:
    explicit SevenScenesSource(SevenScenesSequence sequence) : m_sequence(std::move(sequence)) {}
    const char* layout() const override { return "7-Scenes"; }
    const Intrinsics& intrinsics() const override { return m_sequence.intrinsics; }
    const std::vector<int>& frame_ids() const override { return m_sequence.frame_ids; }
    std::string frame_location(int id) const override { return depth_path(m_sequence, id).string(); }
    Result<RgbdSourceFrame> load(int id, bool with_color) const override {
        auto frame = load_frame(m_sequence, id, with_color);
        if (!frame) return frame.error();
        RgbdSourceFrame out;
        out.id = id;
        out.timestamp_s = double(id) / 30.0;  // the dataset has no timestamps; Kinect v1 runs at 30 Hz
        out.depth_mm = std::move(frame->depth);
        out.color = std::move(frame->color);
        out.camera_to_world = frame->camera_to_world;
        return out;
    }

private:
    SevenScenesSequence m_sequence;
};

class SequenceSource final : public RgbdSource {
public:
    static Result<std::unique_ptr<RgbdSource>> open(const std::filesystem::path& dir) {
        auto sequence = open_sequence(dir);
        if (!sequence) return sequence.error();
        const auto json = dir / kSequenceJson;
        if (!sequence->info.depth)
            return make_error("sequence " + quoted(json) + ": field 'depth': the sequence has no depth stream");
        if (!sequence->info.depth->calibration)
            return make_error("sequence " + quoted(json) +
                              ": field 'depth.intrinsics' is null; the depth camera's intrinsics are needed");
        auto source = std::unique_ptr<SequenceSource>(new SequenceSource());
        source->m_intrinsics = sequence->info.depth->calibration->pinhole;
        for (size_t i = 0; i < sequence->frames.size(); ++i) source->m_ids.push_back(int(i));
        source->m_sequence = std::move(*sequence);
        return std::unique_ptr<RgbdSource>(std::move(source));
    }

    const char* layout() const override { return "sequence"; }
    const Intrinsics& intrinsics() const override { return m_intrinsics; }
    const std::vector<int>& frame_ids() const override { return m_ids; }
    std::string frame_location(int id) const override {
        if (id >= 0 && size_t(id) < m_sequence.frames.size()) return (m_sequence.dir / m_sequence.frames[size_t(id)].depth_file).string();
        return "frame " + std::to_string(id) + " of " + quoted(m_sequence.dir / kSequenceJson);
    }

    Result<RgbdSourceFrame> load(int id, bool with_color) const override {
        if (id < 0 || size_t(id) >= m_sequence.frames.size())
            return make_error("sequence " + quoted(m_sequence.dir) + ": no frame " + std::to_string(id));
        const auto index = size_t(id);
        const SequenceInfo& info = m_sequence.info;
        if (with_color) {
            if (!info.color)
                return make_error("sequence " + quoted(m_sequence.dir / kSequenceJson) + ": field 'color': no colour stream");
            if (info.color->width != info.depth->width || info.color->height != info.depth->height)
                return make_error("sequence " + quoted(m_sequence.dir / kSequenceJson) + ": colour is " +
                                  std::to_string(info.color->width) + "x" + std::to_string(info.color->height) +
                                  ", depth " + std::to_string(info.depth->width) + "x" +
                                  std::to_string(info.depth->height) + "; colour registered to depth is needed");
        }
        auto frame = read_frame(m_sequence, index, {.color = with_color, .depth = true});
        if (!frame) return frame.error();
        RgbdSourceFrame out;
        out.id = id;
        out.timestamp_s = double(m_sequence.frames[index].timestamp_us) * 1e-6;
        out.color = std::move(frame->color);
        out.camera_to_world = frame_groundtruth(m_sequence, index).camera_to_world;
        if (info.depth->encoding == DepthEncoding::png_u16 && info.depth->unit_m == 0.001) {
            out.depth_mm = std::move(frame->depth_raw);
            return out;
        }
        // Another unit: metres, then the nearest millimetre.
        const int w = info.depth->width, h = info.depth->height;
        out.depth_mm = Image<uint16_t>(w, h);
        for (size_t p = 0; p < out.depth_mm.pixels.size(); ++p) {
            const double metres = info.depth->encoding == DepthEncoding::png_u16
                                      ? double(frame->depth_raw.pixels[p]) * info.depth->unit_m
                                      : double(frame->depth_m.pixels[p]);
            const double mm = std::round(metres * 1000.0);
            out.depth_mm.pixels[p] = std::isfinite(mm) && mm > 0 && mm <= 65535 ? uint16_t(mm) : uint16_t(0);
        }
        return out;
    }

private:
    SequenceSource() = default;
    Sequence m_sequence;
    Intrinsics m_intrinsics;
    std::vector<int> m_ids;
};

}  // namespace

Result<std::unique_ptr<RgbdSource>> open_rgbd_source(const std::filesystem::path& dir) {
    if (is_sequence_dir(dir)) return SequenceSource::open(dir);
    auto sequence = open_seven_scenes(dir);
    if (!sequence) return sequence.error();
    return std::unique_ptr<RgbdSource>(std::make_unique<SevenScenesSource>(std::move(*sequence)));
}

}  // namespace headon::io
