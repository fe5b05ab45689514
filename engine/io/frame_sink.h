#pragma once
// Where rendered frames go (`headon render`, later reenactment): an mp4 file (OpenCV's video
// writer, MPEG-4 part 2 'mp4v', the codec every OpenCV build with FFmpeg can write) or a folder of
// PNG frames NNNNNN.png. Both appear whole or not at all: the mp4 is written to a hidden sibling
// and renamed by finish(); the folder is an AtomicFolder (replacing only a folder of such frames
// or an empty one). Destroying an unfinished sink removes what it wrote.
#include <filesystem>
#include <memory>
#include <optional>

#include <glm/glm.hpp>

#include "engine/io/atomic_folder.h"
#include "engine/util/image.h"
#include "engine/util/result.h"

namespace cv {
class VideoWriter;
}

namespace headon::io {

class FrameSink {
public:
    // `path` ending in .mp4: a video at `fps`; anything else: a PNG folder. Errors name the path:
    // a parent folder that does not exist, an existing file or folder that may not be replaced, a
    // video writer that cannot be opened.
    static Result<FrameSink> create(const std::filesystem::path& path, double fps, int width, int height);
    FrameSink(FrameSink&&) noexcept;
    FrameSink& operator=(FrameSink&&) = delete;
    ~FrameSink();
    Result<void> write(const Image<glm::u8vec3>& frame);
    Result<void> finish();
    size_t frames() const { return m_frames; }

private:
    FrameSink() = default;
    std::filesystem::path m_path, m_partial_file;
    std::optional<AtomicFolder> m_folder;
    std::unique_ptr<cv::VideoWriter> m_video;
    int m_width = 0, m_height = 0;
    size_t m_frames = 0;
    bool m_finished = false;
};

}  // namespace headon::io
