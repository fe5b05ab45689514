#include "engine/io/image_io.h"

#include <array>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/util/quoted.h"

namespace headon::io {
namespace {

// The file is read here rather than by cv::imread so that "missing", "unreadable" and "corrupt"
// get different messages: imread answers all three with the same empty Mat.
Result<std::vector<unsigned char>> read_bytes(const std::filesystem::path& path, const char* what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status))
        return make_error(std::string(what) + " " + quoted(path) + ": no such file");
    if (!std::filesystem::is_regular_file(status))
        return make_error(std::string(what) + " " + quoted(path) + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error(std::string(what) + " " + quoted(path) + ": cannot open for reading");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad()) return make_error(std::string(what) + " " + quoted(path) + ": read error");
    if (bytes.empty()) return make_error(std::string(what) + " " + quoted(path) + ": empty file");
    return bytes;
}

// Decodes with OpenCV, turning its exceptions (and its silent empty Mat) into errors.
Result<cv::Mat> decode(const std::vector<unsigned char>& bytes, int flags, const std::filesystem::path& path,
                       const char* what) {
    cv::Mat decoded;
    try {
        const cv::Mat buffer(1, int(bytes.size()), CV_8UC1, const_cast<unsigned char*>(bytes.data()));
        decoded = cv::imdecode(buffer, flags);
    } catch (const cv::Exception& e) {
        return make_error(std::string(what) + " " + quoted(path) + ": OpenCV could not decode it (" + e.what() + ")");
    }
    if (decoded.empty())
        return make_error(std::string(what) + " " + quoted(path) +
                          ": corrupt, truncated or unsupported image (OpenCV decoded nothing)");
    return decoded;
}

// libjpeg decodes a truncated JPEG into a full-size image with a grey bottom and only a warning,
// so truncation is checked here: the last scan (SOS, FF DA) must be followed by end-of-image (FF D9).
// Inside entropy-coded data every FF is stuffed (FF 00) or a restart marker (FF D0-D7), so neither
// marker can occur by accident; an EXIF thumbnail's own EOI lies before the main image's last SOS.
bool is_truncated_jpeg(const std::vector<unsigned char>& b) {
    if (b.size() < 3 || b[0] != 0xFF || b[1] != 0xD8 || b[2] != 0xFF) return false;  // not a JPEG
    size_t last_sos = 0;
    for (size_t i = 0; i + 1 < b.size(); ++i)
        if (b[i] == 0xFF && b[i + 1] == 0xDA) last_sos = i;
    for (size_t i = last_sos + 2; i + 1 < b.size(); ++i)
        if (b[i] == 0xFF && b[i + 1] == 0xD9) return false;
    return true;
}

std::string describe_type(const cv::Mat& m) {
    static const std::array<const char*, 8> depths = {"8-bit unsigned", "8-bit signed", "16-bit unsigned",
                                                      "16-bit signed",  "32-bit int",   "32-bit float",
                                                      "64-bit float",   "16-bit float"};
    const int depth = m.depth();
    const std::string d = depth >= 0 && depth < int(depths.size()) ? depths[size_t(depth)] : "unknown-depth";
    return d + ", " + std::to_string(m.channels()) + (m.channels() == 1 ? " channel" : " channels");
}

}  // namespace

Result<Image<uint16_t>> read_depth_png(const std::filesystem::path& path) {
    auto bytes = read_bytes(path, "depth PNG");
    if (!bytes) return bytes.error();
    // Checked before decoding because imdecode would happily accept a 16-bit TIFF, and the contract
    // (and docs/formats.md) say PNG.
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes->size() < sizeof(signature) || std::memcmp(bytes->data(), signature, sizeof(signature)) != 0)
        return make_error("depth PNG " + quoted(path) + ": not a PNG file (bad signature)");
    auto mat = decode(*bytes, cv::IMREAD_UNCHANGED, path, "depth PNG");
    if (!mat) return mat.error();
    if (mat->type() != CV_16UC1)
        return make_error("depth PNG " + quoted(path) + ": expected 16-bit unsigned, 1 channel; got " +
                          describe_type(*mat));
    Image<uint16_t> image(mat->cols, mat->rows);
    for (int y = 0; y < mat->rows; ++y)
        std::memcpy(&image.at(0, y), mat->ptr<uint16_t>(y), size_t(mat->cols) * sizeof(uint16_t));
    return image;
}

Result<Image<uint8_t>> read_grey_png(const std::filesystem::path& path) {
    auto bytes = read_bytes(path, "grey PNG");
    if (!bytes) return bytes.error();
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes->size() < sizeof(signature) || std::memcmp(bytes->data(), signature, sizeof(signature)) != 0)
        return make_error("grey PNG " + quoted(path) + ": not a PNG file (bad signature)");
    auto mat = decode(*bytes, cv::IMREAD_UNCHANGED, path, "grey PNG");
    if (!mat) return mat.error();
    if (mat->type() != CV_8UC1)
        return make_error("grey PNG " + quoted(path) + ": expected 8-bit unsigned, 1 channel; got " + describe_type(*mat));
    Image<uint8_t> image(mat->cols, mat->rows);
    for (int y = 0; y < mat->rows; ++y) std::memcpy(&image.at(0, y), mat->ptr<uint8_t>(y), size_t(mat->cols));
    return image;
}

Result<Image<glm::u8vec3>> read_color(const std::filesystem::path& path) {
    auto bytes = read_bytes(path, "colour image");
    if (!bytes) return bytes.error();
    if (is_truncated_jpeg(*bytes))
        return make_error("colour image " + quoted(path) + ": truncated JPEG (no end-of-image marker after the last scan)");
    auto mat = decode(*bytes, cv::IMREAD_COLOR, path, "colour image");
    if (!mat) return mat.error();
    if (mat->type() != CV_8UC3)  // IMREAD_COLOR promises this; checked so a change in OpenCV cannot slip by
        return make_error("colour image " + quoted(path) + ": decoded as " + describe_type(*mat) +
                          ", expected 8-bit, 3 channels");
    Image<glm::u8vec3> image(mat->cols, mat->rows);
    for (int y = 0; y < mat->rows; ++y) {
        const cv::Vec3b* row = mat->ptr<cv::Vec3b>(y);
        for (int x = 0; x < mat->cols; ++x) image.at(x, y) = glm::u8vec3(row[x][2], row[x][1], row[x][0]);
    }
    return image;
}

Result<void> check_image_size(const std::filesystem::path& path, int width, int height, int expected_width,
                              int expected_height) {
    if (width == expected_width && height == expected_height) return {};
    return make_error(quoted(path) + " is " + std::to_string(width) + "x" + std::to_string(height) + ", expected " +
                      std::to_string(expected_width) + "x" + std::to_string(expected_height));
}

}  // namespace headon::io
