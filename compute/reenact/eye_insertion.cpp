#include "compute/reenact/eye_insertion.h"

#include <algorithm>
#include <fstream>

#include "compute/poisson/poisson_blender.h"
#include "compute/poisson/poisson_passes.h"
#include "engine/io/image_io.h"
#include "engine/util/pixel_packing.h"
#include "engine/util/quoted.h"

namespace headon::reenact {

namespace fs = std::filesystem;

std::optional<EyeBlend> EyeTransition::next(int wanted) {
    if (wanted < 0) {
        reset();
        return std::nullopt;
    }
    if (m_target < 0) {
        m_target = m_from = wanted;
        m_step = m_frames;  // the first frame shows its class whole
    } else if (wanted != m_target) {
        // Fade from what dominated the last frame: a change during a fade starts from the texture
        // that was mostly visible, so the picture never jumps back by more than half a change.
        m_from = weight() >= 0.5 ? m_target : m_from;
        m_target = wanted;
        m_step = 1;
    } else if (m_step < m_frames) {
        ++m_step;
    }
    EyeBlend blend{m_target, m_from, weight()};
    if (blend.weight >= 1.0) blend.previous = blend.current;
    return blend;
}

namespace {

Result<glm::dvec3> vec3_of(const nlohmann::json& j, const char* key, const fs::path& file) {
    if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3 || !j[key][0].is_number() || !j[key][1].is_number() ||
        !j[key][2].is_number())
        return make_error(quoted(file) + ": crop." + key + " must be an array of 3 numbers");
    return glm::dvec3(j[key][0].get<double>(), j[key][1].get<double>(), j[key][2].get<double>());
}

}  // namespace

Result<EyeTextureSet> load_eye_textures(const fs::path& eyes_dir) {
    const fs::path file = eyes_dir / "eyes.json";
    std::ifstream in(file);
    if (!in) return make_error(quoted(file) + " cannot be read (the rig has no eye calibration?)");
    const nlohmann::json index = nlohmann::json::parse(in, nullptr, false);
    if (index.is_discarded()) return make_error(quoted(file) + " is not valid JSON");
    if (!index.contains("crop") || !index["crop"].is_object()) return make_error(quoted(file) + " has no \"crop\" object");
    const nlohmann::json& c = index["crop"];
    EyeTextureSet set;
    auto center = vec3_of(c, "center", file), x_axis = vec3_of(c, "x_axis", file), y_axis = vec3_of(c, "y_axis", file);
    if (!center) return center.error();
    if (!x_axis) return x_axis.error();
    if (!y_axis) return y_axis.error();
    set.crop.center = *center, set.crop.x_axis = *x_axis, set.crop.y_axis = *y_axis;
    auto right_eye = vec3_of(c, "right_eye", file), left_eye = vec3_of(c, "left_eye", file);
    if (!right_eye) return right_eye.error();
    if (!left_eye) return left_eye.error();
    set.crop.right_eye = *right_eye, set.crop.left_eye = *left_eye;
    if (!c.contains("pixel_m") || !c["pixel_m"].is_number() || !(c["pixel_m"].get<double>() > 0))
        return make_error(quoted(file) + ": crop.pixel_m must be a positive number");
    set.crop.pixel_m = c["pixel_m"].get<double>();
    if (!c.contains("width") || !c["width"].is_number_integer() || !c.contains("height") || !c["height"].is_number_integer() ||
        c["width"].get<int>() <= 0 || c["height"].get<int>() <= 0 || c["width"].get<int>() > 4096 || c["height"].get<int>() > 4096)
        return make_error(quoted(file) + ": crop.width and crop.height must be integers in 1…4096");
    set.crop.width = c["width"].get<int>(), set.crop.height = c["height"].get<int>();
    if (index.contains("closed_class") && index["closed_class"].is_number_integer()) set.closed_class = index["closed_class"].get<int>();
    if (!index.contains("classes") || !index["classes"].is_array() || index["classes"].empty())
        return make_error(quoted(file) + " has no \"classes\"");
    const size_t texture_pixels = size_t(set.crop.width) * size_t(set.crop.height);
    for (const nlohmann::json& entry : index["classes"]) {
        if (!entry.contains("id") || !entry["id"].is_number_integer() || entry["id"].get<int>() < 0 || entry["id"].get<int>() > 255 ||
            !entry.contains("texture") || !entry["texture"].is_string())
            return make_error(quoted(file) + ": every class needs an \"id\" in 0…255 and a \"texture\" file name");
        const size_t id = size_t(entry["id"].get<int>());
        const fs::path texture_file = eyes_dir / entry["texture"].get<std::string>();
        auto image = io::read_color(texture_file);
        if (!image) return make_error(quoted(texture_file) + ": " + image.error().reason);
        if (image->width != set.crop.width || image->height != set.crop.height)
            return make_error(quoted(texture_file) + " is " + std::to_string(image->width) + "×" + std::to_string(image->height) +
                              ", the crop in " + quoted(file) + " is " + std::to_string(set.crop.width) + "×" +
                              std::to_string(set.crop.height));
        if (set.present.size() <= id) set.present.resize(id + 1, false), set.words.resize((id + 1) * texture_pixels, 0u);
        for (size_t i = 0; i < texture_pixels; ++i) set.words[id * texture_pixels + i] = pack_rgba_word(image->pixels[i]);
        set.present[id] = true;
    }
    if (set.closed_class >= int(set.present.size()) || (set.closed_class >= 0 && !set.present[size_t(set.closed_class)]))
        return make_error(quoted(file) + ": closed_class " + std::to_string(set.closed_class) + " has no texture");
    return set;
}

Result<std::unique_ptr<EyeInsertion>> EyeInsertion::create(gpu::Context& context, const io::RigBundle& rig,
                                                           const EyeInsertionParams& params) {
    if (auto ok = poisson::check_params(params.poisson); !ok) return make_error("eye insertion: " + ok.error().reason);
    if (rig.colour.width <= 0 || rig.colour.height <= 0) return make_error(quoted(rig.dir / "rig.json") + ": no colour camera size");
    auto textures = load_eye_textures(rig.eyes_dir);
    if (!textures) return textures.error();
    std::unique_ptr<EyeInsertion> out(new EyeInsertion(params, std::move(*textures), rig.colour));
    auto buffer = passes::PersistentBuffer::create(context, out->m_textures.words.size() * 4, "reenact.eye_textures");
    if (!buffer) return buffer.error();
    out->m_texture_buffer = std::move(*buffer);
    out->m_texture_buffer->set(out->m_textures.words);
    if (params.warm_start) {
        auto warm = poisson::WarmStart::create(context, uint32_t(rig.colour.width), uint32_t(rig.colour.height), "eyes.poisson.warm");
        if (!warm) return warm.error();
        out->m_warm = std::move(*warm);
    }
    return out;
}

graph::BufferHandle EyeInsertion::add(graph::FrameGraph& graph, graph::BufferHandle frame_words, const glm::dmat4& colour_from_head,
                                      int gaze_class, bool closed, const landmarks::LandmarkPoints& target_landmarks) {
    int wanted = closed ? m_textures.closed_class : gaze_class;
    if (wanted >= int(m_textures.present.size()) || (wanted >= 0 && !m_textures.present[size_t(wanted)])) wanted = -1;
    auto setup = wanted < 0 ? std::nullopt
                            : eye_warp_setup(m_textures.crop, m_camera, colour_from_head, target_landmarks,
                                             m_params.poisson.border, m_params.warp);
    if (!setup || !poisson::check_window(setup->width, setup->height, setup->window)) {
        forget();  // the eyes are out: the next insertion starts with its class whole, and cold
        return frame_words;
    }
    const EyeBlend blend = *m_transition.next(wanted);
    setup->class_current = uint32_t(blend.current), setup->class_previous = uint32_t(blend.previous);
    setup->weight_current = blend.weight;

    const EyeWarpImages warped = add_eye_warp(graph, m_texture_buffer->import(graph), *setup);
    poisson::PoissonInputs in{.frame_width = setup->width, .frame_height = setup->height};
    in.destination = frame_words, in.source = warped.words, in.mask = warped.mask, in.window = setup->window;
    m_last_warm = m_warm && m_warm->attach(graph, in);
    const poisson::PoissonSolve solve = poisson::add_poisson_solve(graph, in, m_params.poisson, "eyes.poisson");
    m_last_blend = blend;
    m_last_setup = setup;
    return poisson::add_poisson_paste(graph, frame_words, solve, in, "eyes.poisson");
}

}  // namespace headon::reenact
