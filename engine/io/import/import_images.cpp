// A folder of colour images (PNG, JPEG, BMP, PPM/PGM, TIFF, WebP) in file-name order → a
// colour-only sequence.
//  - Timestamps: index / --fps (default 30).
//  - Colour: 8-bit RGB PNG and JPEG files are copied byte for byte (bit-exact); any other file
//    (another format, grey, RGBA, 16-bit, palette) is decoded (grey → three equal channels, alpha
//    dropped, 16 → 8 bits, as image_io.h's read_color) and written as a lossless PNG.
//  - All images must have the size of the first; intrinsics unknown unless --color-intrinsics.
#include <system_error>

#include "engine/io/image_io.h"
#include "engine/io/image_probe.h"
#include "engine/io/import/import_common.h"

namespace headon::io {
namespace {


// True when the file can be copied into a sequence unchanged.
bool copyable(const std::filesystem::path& file) {
    auto header = probe_image(file);
    return header && header->kind != ImageFileKind::exr && header->bits == 8 && header->channels == 3 && !header->palette;
}

class ImageFolderImporter final : public Importer {
public:
    ImageFolderImporter(SequenceInfo info, std::vector<std::filesystem::path> files, double fps,
                        std::vector<std::string> notes)
        : m_info(std::move(info)), m_files(std::move(files)), m_fps(fps) {
        m_notes = std::move(notes);
    }
    const SequenceInfo& info() const override { return m_info; }
    size_t frame_count() const override { return m_files.size(); }

    Result<std::optional<WriterFrame>> next() override {
        if (m_next >= m_files.size()) return std::optional<WriterFrame>();
        const std::filesystem::path& file = m_files[m_next];
        WriterFrame f;
        f.timestamp_us = import::nominal_timestamp_us(int64_t(m_next), m_fps);
        if (copyable(file)) {
            f.color = file;
        } else {
            auto image = read_color(file);
            if (!image) return image.error();
            f.color = std::move(*image);
        }
        ++m_next;
        return std::optional<WriterFrame>(std::move(f));
    }

private:
    SequenceInfo m_info;
    std::vector<std::filesystem::path> m_files;
    double m_fps;
    size_t m_next = 0;
};

}  // namespace

Result<std::unique_ptr<Importer>> open_image_folder_importer(const std::filesystem::path& src,
                                                             const ImportOptions& options) {
    std::error_code ec;
    if (!std::filesystem::is_directory(src, ec)) return make_error("image folder " + quoted(src) + ": no such directory");
    if (!(options.fps > 0)) return make_error("image folder " + quoted(src) + ": --fps must be positive");
    auto files = import::list_files(src, {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".pgm", ".pnm", ".tif", ".tiff", ".webp"});
    if (files.empty()) return make_error("image folder " + quoted(src) + ": no image files (png, jpg, bmp, ppm, tif, webp)");
    std::vector<std::string> notes;
    if (options.max_frames && *options.max_frames < files.size()) {
        notes.push_back("kept the first " + std::to_string(*options.max_frames) + " of " + std::to_string(files.size()) +
                        " images (--max-frames)");
        files.resize(*options.max_frames);
    }
    ColorStream color;
    auto first = read_color(files.front());  // decodes any format; the size is what the sequence stores
    if (!first) return first.error();
    color.width = first->width;
    color.height = first->height;
    SequenceInfo info;
    info.sensor = "image files";
    info.color = color;
    import::apply_color_override(info, options, notes);
    info.provenance = {{"importer", "images"},
                       {"source", std::filesystem::absolute(src, ec).string()},
                       {"fps", options.fps},
                       {"timestamps", "index / fps, files in name order"}};
    notes.push_back(std::to_string(files.size()) + " images in name order at " + import::format_number(options.fps) +
                    " fps; colour only");
    return std::unique_ptr<Importer>(
        std::make_unique<ImageFolderImporter>(std::move(info), std::move(files), options.fps, std::move(notes)));
}

}  // namespace headon::io
