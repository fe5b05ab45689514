#include "engine/io/image_probe.h"

#include <array>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <system_error>
#include <vector>

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>

#include "engine/util/quoted.h"

namespace headon::io {
namespace {

uint32_t big_endian(const unsigned char* p, int bytes) {
    uint32_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
    return v;
}

Result<ImageHeader> probe_png(std::ifstream& in, const std::filesystem::path& path) {
    // Signature (8), IHDR length (4), "IHDR" (4), width, height (4 each), bit depth, colour type.
    std::array<unsigned char, 26> b{};
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(b.data()), b.size()))
        return make_error("image " + quoted(path) + ": PNG header cut short");
    if (std::memcmp(b.data() + 12, "IHDR", 4) != 0)
        return make_error("image " + quoted(path) + ": PNG without an IHDR chunk first");
    ImageHeader h;
    h.kind = ImageFileKind::png;
    h.width = int(big_endian(b.data() + 16, 4));
    h.height = int(big_endian(b.data() + 20, 4));
    h.bits = b[24];
    switch (b[25]) {
        case 0: h.channels = 1; break;
        case 2: h.channels = 3; break;
        case 3: h.channels = 3; h.palette = true; break;
        case 4: h.channels = 2; break;
        case 6: h.channels = 4; break;
        default: return make_error("image " + quoted(path) + ": PNG colour type " + std::to_string(b[25]) + " is invalid");
    }
    if (h.width <= 0 || h.height <= 0) return make_error("image " + quoted(path) + ": PNG with a zero size");
    return h;
}

// Walks the marker segments from SOI to the first start-of-frame (SOF0–SOF15 except DHT C4, JPG C8
// and DAC CC), which holds precision, height, width and the number of components.
Result<ImageHeader> probe_jpeg(std::ifstream& in, const std::filesystem::path& path) {
    in.seekg(2);
    for (int segments = 0; segments < 1000; ++segments) {
        unsigned char marker[2];
        if (!in.read(reinterpret_cast<char*>(marker), 2) || marker[0] != 0xFF)
            return make_error("image " + quoted(path) + ": JPEG header is corrupt or cut short (no frame header)");
        while (marker[1] == 0xFF)  // fill bytes
            if (!in.read(reinterpret_cast<char*>(marker + 1), 1))
                return make_error("image " + quoted(path) + ": JPEG header cut short");
        const unsigned m = marker[1];
        if (m == 0xD8 || m == 0x01 || (m >= 0xD0 && m <= 0xD7)) continue;  // markers without a length
        if (m == 0xDA || m == 0xD9)
            return make_error("image " + quoted(path) + ": JPEG without a frame header before its scan");
        unsigned char length_bytes[2];
        if (!in.read(reinterpret_cast<char*>(length_bytes), 2))
            return make_error("image " + quoted(path) + ": JPEG header cut short");
        const uint32_t length = big_endian(length_bytes, 2);
        if (length < 2) return make_error("image " + quoted(path) + ": JPEG segment with a bad length");
        const bool sof = m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC;
        if (sof) {
            unsigned char f[6];
            if (length < 8 || !in.read(reinterpret_cast<char*>(f), 6))
                return make_error("image " + quoted(path) + ": JPEG frame header cut short");
            ImageHeader h;
            h.kind = ImageFileKind::jpeg;
            h.bits = f[0];
            h.height = int(big_endian(f + 1, 2));
            h.width = int(big_endian(f + 3, 2));
            h.channels = f[5];
            if (h.width <= 0 || h.height <= 0)
                return make_error("image " + quoted(path) + ": JPEG with a zero size (DNL images are not supported)");
            return h;
        }
        in.seekg(std::streamoff(length - 2), std::ios::cur);
    }
    return make_error("image " + quoted(path) + ": JPEG with too many segments before its frame header");
}

Result<ImageHeader> probe_exr(const std::filesystem::path& path) {
    try {
        Imf::InputFile file(path.c_str());
        const Imf::Header& header = file.header();
        const Imath::Box2i window = header.dataWindow();
        ImageHeader h;
        h.kind = ImageFileKind::exr;
        h.width = window.max.x - window.min.x + 1;
        h.height = window.max.y - window.min.y + 1;
        h.floating = true;
        for (auto it = header.channels().begin(); it != header.channels().end(); ++it) {
            ++h.channels;
            const Imf::PixelType type = it.channel().type;
            h.bits = type == Imf::HALF ? 16 : 32;
            if (type != Imf::FLOAT) h.floating = false;
        }
        return h;
    } catch (const std::exception& e) {
        return make_error("image " + quoted(path) + ": not a readable OpenEXR file (" + e.what() + ")");
    }
}

}  // namespace

std::string ImageHeader::describe() const {
    if (kind == ImageFileKind::exr)
        return "EXR " + std::to_string(channels) + (floating ? " float32" : " non-float32") +
               (channels == 1 ? " channel" : " channels");
    std::string text = (kind == ImageFileKind::png ? "PNG " : "JPEG ") + std::to_string(bits) + "-bit ";
    if (palette) return text + "palette";
    if (kind == ImageFileKind::png) {
        static const char* names[] = {"", "grey", "grey+alpha", "RGB", "RGBA"};
        return text + names[channels];
    }
    return text + std::to_string(channels) + (channels == 1 ? " channel" : " channels");
}

Result<ImageHeader> probe_image(const std::filesystem::path& path) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (!std::filesystem::exists(status)) return make_error("image " + quoted(path) + ": no such file");
    if (!std::filesystem::is_regular_file(status)) return make_error("image " + quoted(path) + ": not a regular file");
    std::ifstream in(path, std::ios::binary);
    if (!in) return make_error("image " + quoted(path) + ": cannot open for reading");
    std::array<unsigned char, 8> magic{};
    in.read(reinterpret_cast<char*>(magic.data()), magic.size());
    const std::streamsize got = in.gcount();
    in.clear();
    static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (got >= 8 && std::memcmp(magic.data(), png, 8) == 0) return probe_png(in, path);
    if (got >= 3 && magic[0] == 0xFF && magic[1] == 0xD8 && magic[2] == 0xFF) return probe_jpeg(in, path);
    if (got >= 4 && magic[0] == 0x76 && magic[1] == 0x2F && magic[2] == 0x31 && magic[3] == 0x01) {
        in.close();
        return probe_exr(path);
    }
    if (got == 0) return make_error("image " + quoted(path) + ": empty file");
    return make_error("image " + quoted(path) + ": not a PNG, JPEG or OpenEXR file (unknown signature)");
}

}  // namespace headon::io
