// Video files (mp4, mkv, avi, ... whatever OpenCV's FFmpeg backend decodes) → a colour-only sequence.
//  - Timestamps: frame index / the container's frame rate (CAP_PROP_FPS), in whole microseconds;
//    --fps when the container gives none. (Presentation timestamps of variable-rate files are not
//    used: the sequence then plays at the nominal rate.)
//  - Colour: each decoded frame written as a lossless PNG, so the sequence reads back exactly the
//    pixels the decoder produced (the video itself is lossy; that loss happened before us).
//  - Intrinsics unknown (null); no depth, no ground truth.
#include <cmath>
#include <exception>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "engine/io/import/import_common.h"

namespace headon::io {
namespace {


class VideoImporter final : public Importer {
public:
    static Result<std::unique_ptr<Importer>> open(const std::filesystem::path& path, const ImportOptions& options) {
        std::error_code ec;
        if (!std::filesystem::is_regular_file(path, ec)) return make_error("video " + quoted(path) + ": no such file");
        auto importer = std::unique_ptr<VideoImporter>(new VideoImporter());
        importer->m_path = path;
        try {
            if (!importer->m_capture.open(path.string(), cv::CAP_FFMPEG) || !importer->m_capture.isOpened())
                return make_error("video " + quoted(path) + ": OpenCV (FFmpeg) cannot open it");
            importer->m_fps = importer->m_capture.get(cv::CAP_PROP_FPS);
            const double count = importer->m_capture.get(cv::CAP_PROP_FRAME_COUNT);
            importer->m_count = count > 0 && std::isfinite(count) ? size_t(count) : 0;
        } catch (const cv::Exception& e) {
            return make_error("video " + quoted(path) + ": OpenCV: " + e.what());
        }
        if (!(importer->m_fps > 0 && std::isfinite(importer->m_fps) && importer->m_fps < 10000)) {
            importer->m_notes.push_back("the container gives no frame rate: " + import::format_number(options.fps) + " fps (--fps)");
            importer->m_fps = options.fps;
        }
        if (options.max_frames && (importer->m_count == 0 || *options.max_frames < importer->m_count)) {
            importer->m_notes.push_back("kept the first " + std::to_string(*options.max_frames) + " of " +
                                        (importer->m_count ? std::to_string(importer->m_count) : std::string("?")) +
                                        " frames (--max-frames)");
            importer->m_count = *options.max_frames;
        }
        importer->m_limit = options.max_frames;
        auto first = importer->decode();
        if (!first) return first.error();
        if (!*first) return make_error("video " + quoted(path) + ": no frame could be decoded");
        importer->m_pending = std::move(**first);
        ColorStream color;
        color.width = importer->m_pending->width;
        color.height = importer->m_pending->height;
        importer->m_info.sensor = "video file";
        importer->m_info.color = color;
        import::apply_color_override(importer->m_info, options, importer->m_notes);
        importer->m_info.provenance = {{"importer", "video"},
                                       {"source", std::filesystem::absolute(path, ec).string()},
                                       {"fps", importer->m_fps},
                                       {"timestamps", "frame index / fps"}};
        importer->m_notes.push_back(std::to_string(color.width) + "x" + std::to_string(color.height) + " at " +
                                    import::format_number(importer->m_fps) + " fps; colour only, intrinsics unknown");
        return std::unique_ptr<Importer>(std::move(importer));
    }

    const SequenceInfo& info() const override { return m_info; }
    size_t frame_count() const override { return m_count; }

    Result<std::optional<WriterFrame>> next() override {
        if (!m_pending) {
            auto frame = decode();
            if (!frame) return frame.error();
            if (!*frame) return std::optional<WriterFrame>();
            m_pending = std::move(**frame);
        }
        if (m_pending->width != m_info.color->width || m_pending->height != m_info.color->height)
            return make_error("video " + quoted(m_path) + ": frame " + std::to_string(m_index) + " is " +
                              std::to_string(m_pending->width) + "x" + std::to_string(m_pending->height) +
                              ", the first frame was " + std::to_string(m_info.color->width) + "x" +
                              std::to_string(m_info.color->height));
        WriterFrame f;
        f.timestamp_us = import::nominal_timestamp_us(int64_t(m_index), m_fps);
        f.color = std::move(*m_pending);
        m_pending.reset();
        ++m_index;
        return std::optional<WriterFrame>(std::move(f));
    }

private:
    VideoImporter() = default;

    // The next decoded frame as RGB, nullopt at the end (or at max_frames).
    Result<std::optional<Image<glm::u8vec3>>> decode() {
        if (m_limit && m_decoded >= *m_limit) return std::optional<Image<glm::u8vec3>>();
        cv::Mat bgr;
        try {
            if (!m_capture.read(bgr) || bgr.empty()) return std::optional<Image<glm::u8vec3>>();
        } catch (const cv::Exception& e) {
            return make_error("video " + quoted(m_path) + ": decoding frame " + std::to_string(m_decoded) + ": " + e.what());
        }
        if (bgr.type() != CV_8UC3)
            return make_error("video " + quoted(m_path) + ": frame " + std::to_string(m_decoded) +
                              " decoded to an unexpected pixel type (not 8-bit, 3 channels)");
        ++m_decoded;
        Image<glm::u8vec3> image(bgr.cols, bgr.rows);
        for (int y = 0; y < bgr.rows; ++y) {
            const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
            for (int x = 0; x < bgr.cols; ++x) image.at(x, y) = glm::u8vec3(row[x][2], row[x][1], row[x][0]);
        }
        return std::optional<Image<glm::u8vec3>>(std::move(image));
    }

    std::filesystem::path m_path;
    cv::VideoCapture m_capture;
    SequenceInfo m_info;
    double m_fps = 0;
    size_t m_count = 0;
    std::optional<size_t> m_limit;
    size_t m_decoded = 0, m_index = 0;
    std::optional<Image<glm::u8vec3>> m_pending;
};

}  // namespace

Result<std::unique_ptr<Importer>> open_video_importer(const std::filesystem::path& source, const ImportOptions& options) {
    return VideoImporter::open(source, options);
}

}  // namespace headon::io
