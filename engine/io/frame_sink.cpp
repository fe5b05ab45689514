#include "engine/io/frame_sink.h"

#include <unistd.h>

#include <cstdio>
#include <random>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "engine/io/image_mat.h"
#include "engine/io/image_write.h"
#include "engine/util/quoted.h"

namespace headon::io {

namespace fs = std::filesystem;

namespace {

bool is_frame_folder(const fs::path& dir) {
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
        const std::string name = entry.path().filename().string();
        if (entry.path().extension() != ".png" || name.size() != 10) return false;
    }
    return !ec;
}

}  // namespace

Result<FrameSink> FrameSink::create(const fs::path& path, double fps, int width, int height) {
    FrameSink sink;
    sink.m_path = path;
    sink.m_width = width, sink.m_height = height;
    std::error_code ec;
    const fs::path parent = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    if (!fs::is_directory(parent, ec)) return make_error("the folder of " + quoted(path) + " does not exist");
    if (path.extension() == ".mp4") {
        if (fs::exists(path, ec) && !fs::is_regular_file(path, ec)) return make_error(quoted(path) + " exists and is not a file: not replaced");
        char suffix[64];
        std::snprintf(suffix, sizeof(suffix), ".partial-%d-%08x.mp4", int(getpid()), unsigned(std::random_device{}()));
        sink.m_partial_file = parent / ("." + path.stem().string() + suffix);
        sink.m_video = std::make_unique<cv::VideoWriter>(sink.m_partial_file.string(), cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                                                         cv::Size(width, height));
        if (!sink.m_video->isOpened()) {
            fs::remove(sink.m_partial_file, ec);
            return make_error("cannot open a video writer for " + quoted(path) + " (OpenCV without FFmpeg?)");
        }
        return sink;
    }
    auto folder = AtomicFolder::create(path, is_frame_folder);
    if (!folder) return make_error("cannot write the frames " + quoted(path) + ": " + folder.error().reason);
    sink.m_folder.emplace(std::move(*folder));
    return sink;
}

FrameSink::FrameSink(FrameSink&& other) noexcept
    : m_path(std::move(other.m_path)), m_partial_file(std::move(other.m_partial_file)), m_folder(std::move(other.m_folder)),
      m_video(std::move(other.m_video)), m_width(other.m_width), m_height(other.m_height), m_frames(other.m_frames),
      m_finished(other.m_finished) {
    other.m_partial_file.clear();
    other.m_finished = true;
}

FrameSink::~FrameSink() {
    if (m_finished) return;
    if (m_video) m_video->release();
    std::error_code ec;
    if (!m_partial_file.empty()) fs::remove(m_partial_file, ec);
}

Result<void> FrameSink::write(const Image<glm::u8vec3>& frame) {
    if (frame.width != m_width || frame.height != m_height)
        return make_error(quoted(m_path) + ": a frame of another size than the first");
    if (m_video) {
        cv::Mat bgr;
        cv::cvtColor(mat_view(frame), bgr, cv::COLOR_RGB2BGR);
        m_video->write(bgr);
    } else {
        char name[32];
        std::snprintf(name, sizeof(name), "%06zu.png", m_frames);
        if (auto ok = write_png_rgb(m_folder->partial() / name, frame); !ok) return ok;
    }
    ++m_frames;
    return {};
}

Result<void> FrameSink::finish() {
    if (m_video) {
        m_video->release();
        std::error_code ec;
        fs::rename(m_partial_file, m_path, ec);
        if (ec) return make_error("cannot rename the video into " + quoted(m_path) + ": " + ec.message());
        m_partial_file.clear();
    } else if (auto ok = m_folder->publish(); !ok) {
        return ok;
    }
    m_finished = true;
    return {};
}

}  // namespace headon::io
