#include "compute/eyes/eye_textures.h"

#include <algorithm>
#include <cmath>
#include <system_error>

#include "engine/io/atomic_file.h"
#include "engine/io/atomic_folder.h"
#include "engine/io/image_write.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::eyes {

Image<glm::vec3> median_texture(const std::vector<const Image<glm::vec3>*>& crops) {
    if (crops.empty()) return {};
    Image<glm::vec3> out(crops[0]->width, crops[0]->height);
    std::vector<double> values(crops.size());
    for (size_t p = 0; p < out.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c) {
            for (size_t i = 0; i < crops.size(); ++i) values[i] = crops[i]->pixels[p][c];
            out.pixels[p][c] = float(median(values));
        }
    return out;
}

Image<glm::u8vec3> to_rgb8(const Image<glm::vec3>& image) {
    Image<glm::u8vec3> out(image.width, image.height);
    for (size_t p = 0; p < image.pixels.size(); ++p)
        for (int c = 0; c < 3; ++c)
            out.pixels[p][c] = uint8_t(std::lround(std::clamp(image.pixels[p][c], 0.f, 1.f) * 255.f));
    return out;
}

Image<glm::u8vec3> texture_sheet(const std::vector<const Image<glm::u8vec3>*>& textures, int columns, int scale) {
    if (textures.empty() || !textures[0] || columns < 1 || scale < 1) return {};
    constexpr int gap = 2;
    const int w = textures[0]->width * scale, h = textures[0]->height * scale;
    const int rows = int((textures.size() + size_t(columns) - 1) / size_t(columns));
    Image<glm::u8vec3> sheet(columns * (w + gap) + gap, rows * (h + gap) + gap, glm::u8vec3(32));
    for (size_t t = 0; t < textures.size(); ++t) {
        const Image<glm::u8vec3>* tex = textures[t];
        if (!tex || tex->width != textures[0]->width || tex->height != textures[0]->height) continue;
        const int x0 = gap + int(t % size_t(columns)) * (w + gap), y0 = gap + int(t / size_t(columns)) * (h + gap);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) sheet.at(x0 + x, y0 + y) = tex->at(x / scale, y / scale);
    }
    return sheet;
}

Result<void> write_eye_folder(const std::filesystem::path& dir, const std::vector<NamedTexture>& textures,
                              const nlohmann::json& index) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        const bool empty = fs::is_directory(dir, ec) && fs::is_empty(dir, ec);
        if (!empty && !fs::exists(dir / "eyes.json", ec))
            return make_error(quoted(dir) + " exists and is not an eye folder (no eyes.json): not replaced");
    }
    auto folder = io::AtomicFolder::create(dir, [](const fs::path& existing) { return fs::exists(existing / "eyes.json"); });
    if (!folder) return folder.error();
    for (const NamedTexture& t : textures)
        if (auto ok = io::write_png_rgb(folder->partial() / t.file, *t.image); !ok) return ok.error();
    if (auto ok = io::write_file_atomic(folder->partial() / "eyes.json", index.dump(2) + "\n"); !ok) return ok.error();
    return folder->publish();
}

}  // namespace headon::eyes
