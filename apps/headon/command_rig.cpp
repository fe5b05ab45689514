// `headon rig inspect RIGDIR [--pictures DIR] [--face-model FILE]`
// A rig bundle (engine/io/rig_bundle.h) summarised, and pictured for a person to open: the alpha
// masks over four keyframes, the skeleton and the skinning weights in false colour over the
// frontal frame, the fitted face over the frontal frame, and one eye texture per gaze class.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "compute/body/skeleton_picture.h"
#include "compute/eyes/eye_textures.h"
#include "compute/facefit/face_fit.h"
#include "compute/facefit/face_fit_picture.h"
#include "engine/io/image_io.h"
#include "engine/io/image_write.h"
#include "engine/io/rig_bundle.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace fs = std::filesystem;

namespace {

void print_rig_help() {
    std::puts(
        "usage: headon rig inspect RIGDIR [options]\n"
        "  --pictures DIR      write masks.png, skeleton.png, face_fit.png and eyes.png into DIR (created)\n"
        "  --face-model FILE   the converted face model for face_fit.png (else --ict TARBALL is converted, ~20 s)");
}

// Four keyframes spread over the recording, half size, side by side: the background dimmed to a
// quarter where the alpha is 0, blended by the alpha in between.
Result<Image<glm::u8vec3>> masks_picture(const io::RigBundle& rig) {
    const size_t count = std::min<size_t>(4, rig.keyframes.size());
    std::vector<Image<glm::u8vec3>> tiles;
    for (size_t t = 0; t < count; ++t) {
        const io::RigKeyframe& key = rig.keyframes[count > 1 ? t * (rig.keyframes.size() - 1) / (count - 1) : 0];
        auto colour = io::read_color(key.color);
        if (!colour) return colour.error();
        auto alpha = io::read_grey_png(key.alpha);
        if (!alpha) return alpha.error();
        if (alpha->width != colour->width || alpha->height != colour->height)
            return make_error(quoted(key.alpha) + " is not the size of its frame " + quoted(key.color));
        Image<glm::u8vec3> tile(colour->width / 2, colour->height / 2);
        for (int y = 0; y < tile.height; ++y)
            for (int x = 0; x < tile.width; ++x) {
                const size_t source = size_t(2 * y) * size_t(colour->width) + size_t(2 * x);
                const float a = float(alpha->pixels[source]) / 255.0f;
                tile.pixels[size_t(y) * size_t(tile.width) + size_t(x)] =
                    glm::u8vec3(glm::vec3(colour->pixels[source]) * (0.25f + 0.75f * a));
            }
        tiles.push_back(std::move(tile));
    }
    std::vector<const Image<glm::u8vec3>*> pointers;
    for (const auto& tile : tiles) pointers.push_back(&tile);
    return eyes::texture_sheet(pointers, int(pointers.size()), 1);
}

const io::RigKeyframe* keyframe_of(const io::RigBundle& rig, size_t frame) {
    for (const io::RigKeyframe& key : rig.keyframes)
        if (key.frame == frame) return &key;
    return nullptr;
}

Result<void> write_pictures(const io::RigBundle& rig, const fs::path& dir, const std::optional<std::string>& face_model_path,
                            const fs::path& ict) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return make_error("--pictures: cannot create " + quoted(dir) + ": " + ec.message());
    auto masks = masks_picture(rig);
    if (!masks) return masks.error();
    if (auto ok = io::write_png_rgb(dir / "masks.png", *masks); !ok) return ok;

    const nlohmann::json& fit = rig.info.at("stages").at("face_fit");
    const io::RigKeyframe* frontal = keyframe_of(rig, fit.at("frontal_frame").get<size_t>());
    if (!frontal) return make_error(quoted(rig.dir) + ": the frontal frame is not among the keyframes");
    auto frame = io::read_color(frontal->color);
    if (!frame) return frame.error();
    const Intrinsics colour = rig.colour;
    const glm::dmat4 camera_from_proxy = frontal->camera_from_part[size_t(io::JointId::torso)];
    const Image<glm::u8vec3> skeleton =
        body::skeleton_picture(*frame, rig.mesh.proxy, rig.mesh.skin, rig.mesh.skeleton, std::nullopt, colour, camera_from_proxy);
    if (auto ok = io::write_png_rgb(dir / "skeleton.png", skeleton); !ok) return ok;

    auto model = load_or_convert_face_model(face_model_path, ict, "rig inspect");
    if (!model) return model.error();
    auto model_to_proxy = io::parse_rigid_rows(fit.at("model_to_proxy"), rig.dir / "rig.json", "stages.face_fit.model_to_proxy");
    if (!model_to_proxy) return model_to_proxy.error();
    const std::vector<glm::dvec3> posed = facefit::posed_model(*model, fit.at("identity").get<std::vector<double>>(),
                                                               fit.at("expression").get<std::vector<double>>(), *model_to_proxy);
    landmarks::LandmarkPoints detected{};
    const auto& points = fit.at("detected_landmarks");
    for (size_t i = 0; i < detected.size() && i < points.size(); ++i)
        detected[i] = glm::dvec2(points[i][0].get<double>(), points[i][1].get<double>());
    const glm::dmat4 camera_from_head = frontal->camera_from_part[size_t(io::JointId::head)];
    if (auto ok = io::write_png_rgb(dir / "face_fit.png",
                                    facefit::face_fit_picture(*frame, *model, posed, colour, camera_from_head, detected));
        !ok)
        return ok;

    if (!rig.eyes_dir.empty()) {
        std::ifstream in(rig.eyes_dir / "eyes.json");
        const auto index = nlohmann::json::parse(in, nullptr, false);
        if (index.is_discarded()) return make_error(quoted(rig.eyes_dir / "eyes.json") + " is not valid JSON");
        std::vector<Image<glm::u8vec3>> textures;
        for (const auto& c : index.at("classes")) {
            auto texture = io::read_color(rig.eyes_dir / c.at("texture").get<std::string>());
            if (!texture) return texture.error();
            textures.push_back(std::move(*texture));
        }
        std::vector<const Image<glm::u8vec3>*> pointers;
        for (const auto& t : textures) pointers.push_back(&t);
        const int columns = index.at("grid").at("columns").get<int>();
        if (auto ok = io::write_png_rgb(dir / "eyes.png", eyes::texture_sheet(pointers, columns, 2)); !ok) return ok;
    }
    return {};
}

}  // namespace

int run_rig(Args& args) {
    const auto verb = args.positional();
    if (args.flag("--help") || !verb) {
        print_rig_help();
        return verb ? 0 : 2;
    }
    if (*verb != "inspect") {
        std::fprintf(stderr, "headon rig: unknown verb '%s' (only `inspect`)\n", verb->c_str());
        return 2;
    }
    const auto dir = args.positional();
    auto pictures = args.value("--pictures");
    auto face_model_path = args.value("--face-model");
    const fs::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    if (!args.finish("rig inspect")) return 2;
    if (!dir) {
        std::fprintf(stderr, "headon rig inspect: RIGDIR is required\n");
        print_rig_help();
        return 2;
    }
    auto rig = io::open_rig_bundle(*dir);
    if (!rig) {
        std::fprintf(stderr, "headon rig inspect: %s\n", rig.error().reason.c_str());
        return 1;
    }
    const io::RigMesh& m = rig->mesh;
    std::printf("rig           %s (version %d)\n", dir->c_str(), rig->info.value("version", 0));
    std::printf("proxy         %zu vertices, %zu triangles\n", m.proxy.positions.size(), m.proxy.triangles.size());
    std::printf("blendshapes   %zu targets on %zu moving vertices\n", m.morphs.target_count(), m.morphs.vertices.size());
    for (uint32_t j = 0; j < io::joint_count; ++j) {
        const glm::dvec3 p = m.skeleton.rest_positions[j];
        size_t dominant = 0;
        for (const glm::vec3& w : m.skin)
            if (w[int(j)] >= std::max({w.x, w.y, w.z})) ++dominant;
        std::printf("joint %-7s (%.3f, %.3f, %.3f) m, dominant on %zu vertices\n", io::joint_names[j], p.x, p.y, p.z, dominant);
    }
    for (const auto& [name, mask] : m.masks) {
        const size_t inside = size_t(std::count_if(mask.begin(), mask.end(), [](float v) { return v >= 0.5f; }));
        std::printf("mask %-14s %zu vertices ≥ 0.5\n", name.c_str(), inside);
    }
    std::printf("keyframes     %zu\n", rig->keyframes.size());
    std::printf("eyes          %s\n", rig->eyes_dir.empty() ? "none" : rig->eyes_dir.c_str());
    if (rig->info.contains("seconds")) {
        std::printf("seconds      ");
        for (const auto& [stage, s] : rig->info["seconds"].items()) std::printf(" %s %.1f", stage.c_str(), s.get<double>());
        std::printf("\n");
    }
    if (pictures) {
        try {
            if (auto ok = write_pictures(*rig, *pictures, face_model_path, ict); !ok) {
                std::fprintf(stderr, "headon rig inspect: %s\n", ok.error().reason.c_str());
                return 1;
            }
        } catch (const nlohmann::json::exception& e) {
            std::fprintf(stderr, "headon rig inspect: %s: %s\n", quoted(fs::path(*dir) / "rig.json").c_str(), e.what());
            return 1;
        }
        std::printf("pictures      %s (masks.png, skeleton.png, face_fit.png%s)\n", pictures->c_str(),
                    rig->eyes_dir.empty() ? "" : ", eyes.png");
    }
    return 0;
}

}  // namespace headon::cli
