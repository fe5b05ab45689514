#include "engine/capture/recorder.h"

#include "engine/io/sequence_writer.h"

namespace headon::capture {

io::SequenceInfo sequence_info_for(const SourceInfo& info) {
    io::SequenceInfo s;
    s.sensor = info.sensor;
    if (info.has_color) {
        io::ColorStream c{.width = info.color_width, .height = info.color_height};
        if (info.color_intrinsics) c.calibration = io::CameraCalibration{.pinhole = *info.color_intrinsics};
        s.color = c;
    }
    if (info.has_depth) {
        io::DepthStream d{.width = info.depth_width, .height = info.depth_height, .encoding = io::DepthEncoding::png_u16,
                          .unit_m = info.depth_unit_m};
        if (info.depth_intrinsics) d.calibration = io::CameraCalibration{.pinhole = *info.depth_intrinsics};
        s.depth = d;
    }
    s.depth_to_color = info.depth_to_color;
    s.provenance = {{"recorder", "headon record"}, {"source", info.spec}, {"notes", info.notes},
                    {"depth_registered_to_color", info.depth_registered_to_color},
                    {"timestamps", "the source's: driver/device time for cameras (host steady clock where the device has none), the file's for file sources"}};
    return s;
}

Result<RecordResult> record_sequence(CaptureSource& source, const std::filesystem::path& out, const RecordOptions& options) {
    const SourceInfo& info = source.info();
    auto writer = io::SequenceWriter::create(out, sequence_info_for(info), {.overwrite = options.overwrite});
    if (!writer) return writer.error();
    FrameQueue queue(queue_options_for(info, options.queue_capacity));
    if (auto ok = source.start(queue); !ok) return ok.error();

    RecordResult result;
    const int64_t start = steady_now_us();
    auto elapsed_s = [&] { return double(steady_now_us() - start) * 1e-6; };
    std::optional<Error> failure;
    for (;;) {
        if (options.frames && result.frames >= *options.frames) {
            result.end_reason = std::to_string(result.frames) + " frames recorded";
            break;
        }
        if (options.seconds && elapsed_s() >= *options.seconds) {
            result.end_reason = std::to_string(*options.seconds) + " s recorded";
            break;
        }
        auto frame = queue.pop(std::chrono::milliseconds(100));
        if (!frame) {
            if (!queue.closed()) continue;
            result.end_reason = queue.closed_reason();
            result.device_lost = queue.closed_with_error();
            break;
        }
        io::WriterFrame w;
        w.timestamp_us = frame->timestamp_us();
        if (frame->color) w.color = std::move(frame->color->rgb);
        if (frame->depth) {
            if (frame->color && frame->depth->timestamp_us != frame->color->timestamp_us) w.depth_timestamp_us = frame->depth->timestamp_us;
            w.depth = std::move(frame->depth->depth);
        }
        if (auto ok = writer->add_frame(std::move(w)); !ok) {
            failure = ok.error();
            break;
        }
        ++result.frames;
        if (options.progress) options.progress(result.frames, queue.stats());
    }
    source.stop();
    result.queue = queue.stats();
    result.source = source.status();
    result.seconds = elapsed_s();
    if (failure) return *failure;  // the writer's destructor removes the partial folder
    if (result.frames == 0)
        return make_error("no frame was recorded from " + info.spec + (result.end_reason.empty() ? "" : ": " + result.end_reason) +
                          "; nothing written to '" + out.string() + "'");
    if (auto ok = writer->finish(); !ok) return ok.error();
    return result;
}

}  // namespace headon::capture
