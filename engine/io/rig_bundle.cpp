#include "engine/io/rig_bundle.h"

#include <cstdio>
#include <fstream>

#include "engine/io/atomic_file.h"
#include "engine/io/atomic_folder.h"
#include "engine/io/image_write.h"
#include "engine/io/sequence_json.h"
#include "engine/util/quoted.h"

namespace headon::io {

namespace fs = std::filesystem;

namespace {

std::string frame_stem(size_t frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06zu", frame);
    return name;
}

Result<nlohmann::json> read_json(const fs::path& path) {
    std::ifstream in(path);
    if (!in) return make_error(quoted(path) + " does not exist or cannot be read");
    auto parsed = nlohmann::json::parse(in, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_object()) return make_error(quoted(path) + " is not a JSON object (truncated?)");
    return parsed;
}

Intrinsics camera_of(const nlohmann::json& j) {
    Intrinsics k;
    k.width = j.at("width").get<int>(), k.height = j.at("height").get<int>();
    k.fx = j.at("fx").get<double>(), k.fy = j.at("fy").get<double>(), k.cx = j.at("cx").get<double>(), k.cy = j.at("cy").get<double>();
    return k;
}

}  // namespace

Result<void> write_rig_bundle(const fs::path& dir, const RigBundleWrite& bundle, const RigWriteProgress& progress) {
    if (bundle.alphas.size() != bundle.keyframes.size()) return make_error("rig bundle: one alpha per keyframe is needed");
    if (!bundle.background) return make_error("rig bundle: the background plate is needed");
    auto folder = AtomicFolder::create(dir, [](const fs::path& existing) { return fs::exists(existing / "rig.json"); });
    if (!folder) return make_error("cannot write the rig " + quoted(dir) + ": " + folder.error().reason);
    const fs::path root = folder->partial();
    std::error_code ec;
    fs::create_directories(root / "keyframes", ec);
    if (ec) return make_error("cannot create " + quoted(root / "keyframes") + ": " + ec.message());

    auto glb_bytes = write_rig_glb(root / "rig.glb", bundle.mesh);
    if (!glb_bytes) return glb_bytes.error();
    nlohmann::json frames = nlohmann::json::array();
    for (size_t k = 0; k < bundle.keyframes.size(); ++k) {
        const RigKeyframe& key = bundle.keyframes[k];
        const std::string stem = frame_stem(key.frame);
        const std::string color = stem + key.color.extension().string(), alpha = stem + "_alpha.png";
        fs::copy_file(key.color, root / "keyframes" / color, ec);
        if (ec) return make_error("cannot copy " + quoted(key.color) + " into the rig: " + ec.message());
        if (auto ok = write_png_grey(root / "keyframes" / alpha, *bundle.alphas[k]); !ok) return ok.error();
        nlohmann::json parts;
        for (uint32_t j = 0; j < joint_count; ++j) parts[joint_names[j]] = rigid_rows_json(key.camera_from_part[j]);
        frames.push_back({{"frame", key.frame}, {"timestamp_us", key.timestamp_us}, {"color", color}, {"alpha", alpha},
                          {"camera_from_part", parts}});
        if (progress) progress(k + 1, bundle.keyframes.size());
    }
    nlohmann::json keyframes = {{"parts", joint_names}, {"frames", frames}};
    if (auto ok = write_file_atomic(root / "keyframes" / "keyframes.json", keyframes.dump(1) + "\n"); !ok) return ok.error();
    if (auto ok = write_png_rgb(root / "background.png", *bundle.background); !ok) return ok.error();
    if (bundle.write_eyes)
        if (auto ok = bundle.write_eyes(root / "eyes"); !ok) return make_error("eyes: " + ok.error().reason);

    nlohmann::json info = bundle.info.is_object() ? bundle.info : nlohmann::json::object();
    info["format"] = "headon-rig";
    info["version"] = k_rig_bundle_version;
    info["files"] = {{"mesh", "rig.glb"}, {"keyframes", "keyframes/keyframes.json"}, {"eyes", bundle.write_eyes ? "eyes" : ""},
                     {"background", "background.png"}};
    info["mesh_bytes"] = *glb_bytes;
    if (auto ok = write_file_atomic(root / "rig.json", info.dump(2) + "\n"); !ok) return ok.error();
    if (auto reopened = open_rig_bundle(root); !reopened)
        return make_error("the rig written to " + quoted(dir) + " does not read back: " + reopened.error().reason);
    return folder->publish();
}

Result<RigBundle> open_rig_bundle(const fs::path& dir) {
    RigBundle rig;
    rig.dir = dir;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return make_error("the rig folder " + quoted(dir) + " does not exist");
    if (!fs::exists(dir / "rig.json", ec)) return make_error(quoted(dir) + " is not a rig folder (no rig.json)");
    auto info = read_json(dir / "rig.json");
    if (!info) return info.error();
    if (info->value("format", "") != "headon-rig") return make_error(quoted(dir / "rig.json") + " is not a HeadOn rig");
    if (info->value("version", 0) != k_rig_bundle_version)
        return make_error(quoted(dir / "rig.json") + " has version " + info->value("version", nlohmann::json()).dump() +
                          "; this build reads version " + std::to_string(k_rig_bundle_version));
    rig.info = std::move(*info);
    try {
        rig.colour = camera_of(rig.info.at("color_camera"));
        rig.depth = camera_of(rig.info.at("depth_camera"));
    } catch (const nlohmann::json::exception& e) {
        return make_error(quoted(dir / "rig.json") + ": the cameras: " + e.what());
    }
    if (rig.colour.width <= 0 || rig.colour.height <= 0 || rig.colour.fx <= 0 || rig.colour.fy <= 0)
        return make_error(quoted(dir / "rig.json") + ": color_camera is not a camera");
    auto depth_to_colour = parse_rigid_rows(rig.info.value("depth_to_color", nlohmann::json()), dir / "rig.json", "depth_to_color");
    if (!depth_to_colour) return depth_to_colour.error();
    rig.depth_to_colour = *depth_to_colour;
    auto mesh = read_rig_glb(dir / "rig.glb");
    if (!mesh) return mesh.error();
    rig.mesh = std::move(*mesh);
    const fs::path keyframes_path = dir / "keyframes" / "keyframes.json";
    auto keyframes = read_json(keyframes_path);
    if (!keyframes) return keyframes.error();
    try {
        for (const auto& entry : keyframes->at("frames")) {
            RigKeyframe key;
            key.frame = entry.at("frame").get<size_t>();
            key.timestamp_us = entry.at("timestamp_us").get<int64_t>();
            key.color = dir / "keyframes" / entry.at("color").get<std::string>();
            key.alpha = dir / "keyframes" / entry.at("alpha").get<std::string>();
            for (const fs::path& file : {key.color, key.alpha})
                if (!fs::exists(file, ec)) return make_error(quoted(keyframes_path) + " names " + quoted(file) + ", which does not exist");
            for (uint32_t j = 0; j < joint_count; ++j) {
                auto pose = parse_rigid_rows(entry.at("camera_from_part").at(joint_names[j]), keyframes_path,
                                             "frame " + std::to_string(key.frame) + " " + joint_names[j]);
                if (!pose) return pose.error();
                key.camera_from_part[j] = *pose;
            }
            rig.keyframes.push_back(std::move(key));
        }
    } catch (const nlohmann::json::exception& e) {
        return make_error(quoted(keyframes_path) + ": " + e.what());
    }
    rig.background = dir / rig.info.value("files", nlohmann::json::object()).value("background", "background.png");
    if (!fs::exists(rig.background, ec)) return make_error(quoted(dir / "rig.json") + " names " + quoted(rig.background) + ", which does not exist");
    const std::string eyes = rig.info.value("files", nlohmann::json::object()).value("eyes", "");
    if (!eyes.empty()) {
        rig.eyes_dir = dir / eyes;
        if (!fs::exists(rig.eyes_dir / "eyes.json", ec)) return make_error(quoted(rig.eyes_dir) + " holds no eyes.json");
    }
    return rig;
}

}  // namespace headon::io
