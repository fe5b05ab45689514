#include "engine/io/image_write.h"

#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <system_error>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/util/quoted.h"

namespace headon::io {
namespace {

void remove_quietly(const std::filesystem::path& path) {
    std::error_code ec;
    std::filesystem::remove(path, ec);
}

Result<void> write_bytes(const std::filesystem::path& path, const std::vector<unsigned char>& bytes) {
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) return make_error("cannot write " + quoted(path) + " (cannot create it)");
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), file) == bytes.size();
    ok = (std::fclose(file) == 0) && ok;
    if (!ok) {
        remove_quietly(path);
        return make_error("cannot write " + quoted(path) + " (disk full or I/O error)");
    }
    return {};
}

Result<void> encode_png(const std::filesystem::path& path, const cv::Mat& mat) {
    std::vector<unsigned char> bytes;
    try {
        // Level 3: within a few per cent of the smallest files at a fraction of level 9's time.
        if (!cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3}))
            return make_error("cannot write " + quoted(path) + " (OpenCV could not encode a PNG)");
    } catch (const cv::Exception& e) {
        return make_error("cannot write " + quoted(path) + " (OpenCV: " + e.what() + ")");
    }
    return write_bytes(path, bytes);
}

}  // namespace

Result<void> write_png_u16(const std::filesystem::path& path, const Image<uint16_t>& image) {
    if (image.empty()) return make_error("cannot write " + quoted(path) + " (empty depth image)");
    const cv::Mat mat(image.height, image.width, CV_16UC1, const_cast<uint16_t*>(image.pixels.data()));
    return encode_png(path, mat);
}

Result<void> write_png_rgb(const std::filesystem::path& path, const Image<glm::u8vec3>& image) {
    if (image.empty()) return make_error("cannot write " + quoted(path) + " (empty colour image)");
    cv::Mat bgr(image.height, image.width, CV_8UC3);
    for (int y = 0; y < image.height; ++y) {
        cv::Vec3b* row = bgr.ptr<cv::Vec3b>(y);
        for (int x = 0; x < image.width; ++x) {
            const glm::u8vec3 c = image.at(x, y);
            row[x] = cv::Vec3b(c.b, c.g, c.r);  // OpenCV stores BGR
        }
    }
    return encode_png(path, bgr);
}

Result<void> write_png_grey(const std::filesystem::path& path, const Image<uint8_t>& image) {
    if (image.empty()) return make_error("cannot write " + quoted(path) + " (empty grey image)");
    const cv::Mat mat(image.height, image.width, CV_8UC1, const_cast<uint8_t*>(image.pixels.data()));
    return encode_png(path, mat);
}

Result<void> write_exr_depth(const std::filesystem::path& path, const Image<float>& metres) {
    if (metres.empty()) return make_error("cannot write " + quoted(path) + " (empty depth image)");
    try {
        Imf::Header header(metres.width, metres.height);
        header.compression() = Imf::ZIP_COMPRESSION;
        header.channels().insert("Z", Imf::Channel(Imf::FLOAT));
        Imf::OutputFile file(path.c_str(), header);
        Imf::FrameBuffer buffer;
        buffer.insert("Z", Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(const_cast<float*>(metres.pixels.data())),
                                      sizeof(float), sizeof(float) * size_t(metres.width)));
        file.setFrameBuffer(buffer);
        file.writePixels(metres.height);
    } catch (const std::exception& e) {
        remove_quietly(path);
        return make_error("cannot write " + quoted(path) + " (OpenEXR: " + e.what() + ")");
    }
    return {};
}

Result<Image<float>> read_exr_depth(const std::filesystem::path& path) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) return make_error("depth EXR " + quoted(path) + ": no such file");
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imf::ChannelList& channels = header.channels();
        int count = 0;
        const char* name = nullptr;
        Imf::PixelType type = Imf::FLOAT;
        for (auto it = channels.begin(); it != channels.end(); ++it, ++count) {
            name = it.name();
            type = it.channel().type;
        }
        if (count != 1)
            return make_error("depth EXR " + quoted(path) + ": expected one channel (depth in metres), found " +
                              std::to_string(count));
        if (type != Imf::FLOAT)
            return make_error("depth EXR " + quoted(path) + ": channel '" + name + "' is " +
                              (type == Imf::HALF ? "half" : "uint") + ", expected float32");
        const Imath::Box2i window = header.dataWindow();
        const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
        Image<float> image(width, height);
        // OpenEXR addresses the buffer by absolute pixel coordinates: shift the base by the window origin.
        char* base = reinterpret_cast<char*>(image.pixels.data()) -
                     (ptrdiff_t(window.min.x) + ptrdiff_t(window.min.y) * width) * ptrdiff_t(sizeof(float));
        Imf::FrameBuffer buffer;
        buffer.insert(name, Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * size_t(width)));
        file.setFrameBuffer(buffer);
        file.readPixels(window.min.y, window.max.y);
        return image;
    } catch (const std::exception& e) {
        return make_error("depth EXR " + quoted(path) + ": corrupt or unreadable (OpenEXR: " + e.what() + ")");
    }
}

}  // namespace headon::io
