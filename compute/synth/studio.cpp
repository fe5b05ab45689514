#include "compute/synth/studio.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <future>
#include <unordered_map>

#include <glm/gtc/matrix_transform.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "compute/synth/actor.h"
#include "compute/synth/actor_geometry.h"
#include "compute/synth/actor_renderer.h"
#include "compute/synth/contact_sheet.h"
#include "compute/synth/random.h"
#include "compute/synth/textures.h"
#include "engine/io/atomic_file.h"
#include "engine/io/mesh_file.h"
#include "engine/io/sequence_json.h"
#include "engine/io/sequence_writer.h"

namespace headon::synth {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

nlohmann::json vec3(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
nlohmann::json vec2(const glm::dvec2& v) { return {v.x, v.y}; }

std::string frame_name(uint32_t i) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06u", i);
    return name;
}

glm::dvec2 project(const Intrinsics& k, const glm::dvec3& p) { return {k.fx * p.x / p.z + k.cx, k.fy * p.y / p.z + k.cy}; }

Result<void> write_mask(const std::filesystem::path& path, const std::vector<uint8_t>& mask, int w, int h) {
    std::vector<unsigned char> bytes;
    const cv::Mat mat(h, w, CV_8UC1, const_cast<uint8_t*>(mask.data()));
    try {
        if (!cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3}))
            return make_error("cannot write " + path.string() + " (OpenCV could not encode a PNG)");
    } catch (const cv::Exception& e) {
        return make_error("cannot write " + path.string() + " (OpenCV: " + e.what() + ")");
    }
    return io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

glm::u8vec3 texel(const Image<glm::u8vec4>& t, glm::vec2 uv) {
    const int x = std::clamp(int(uv.x * float(t.width)), 0, t.width - 1), y = std::clamp(int(uv.y * float(t.height)), 0, t.height - 1);
    return glm::u8vec3(t.at(x, y));
}

// The posed actor in the camera frame: every drawn triangle of the head parts (with the eyes in
// their gaze poses), the hair shell and the body; vertex colours from the albedo textures.
io::TriangleMesh actor_mesh(const ActorGeometry& g, const ActorTextures& textures, const RenderedFrame& rendered,
                            const FrameGeometry& frame) {
    io::TriangleMesh mesh;
    auto add = [&](const std::vector<glm::uvec4>& triangles, auto position, auto normal, auto colour) {
        std::unordered_map<uint32_t, uint32_t> remap;
        for (const glm::uvec4& t : triangles) {
            glm::uvec3 out;
            for (int c = 0; c < 3; ++c) {
                auto [it, inserted] = remap.try_emplace(t[c], uint32_t(mesh.positions.size()));
                if (inserted) {
                    mesh.positions.push_back(position(t[c]));
                    mesh.normals.push_back(normal(t[c]));
                    mesh.colors.push_back(colour(t[c]));
                }
                out[c] = it->second;
            }
            mesh.triangles.push_back(out);
        }
    };
    const std::array<const Image<glm::u8vec4>*, k_part_count> part_textures = {&textures.skin, &textures.mouth, &textures.eyes[0],
                                                                               &textures.eyes[1], &textures.lashes};
    for (size_t p = 0; p < k_part_count; ++p) {
        const glm::dmat4 pose = p == size_t(Part::eye_left) ? frame.eye_poses[0]
                                : p == size_t(Part::eye_right) ? frame.eye_poses[1] : frame.bones.head;
        const glm::dmat3 rotation(pose);
        add(g.parts[p], [&](uint32_t v) { return glm::vec3(pose * glm::dvec4(glm::dvec3(rendered.face_positions[v]), 1.0)); },
            [&](uint32_t v) { return glm::vec3(rotation * glm::dvec3(rendered.face_normals[v])); },
            [&](uint32_t v) { return texel(*part_textures[p], g.atlas_uvs[v]); });
    }
    add(g.hair.triangles, [&](uint32_t v) { return glm::vec3(frame.hair_positions[v]); },
        [&](uint32_t v) { return glm::vec3(frame.hair_normals[v]); }, [&](uint32_t v) { return texel(textures.skin, g.hair.uvs[v]); });
    add(g.body.triangles, [&](uint32_t v) { return glm::vec3(frame.body_positions[v]); },
        [&](uint32_t v) { return glm::vec3(frame.body_normals[v]); }, [&](uint32_t v) { return texel(textures.body, g.body.uvs[v]); });
    return mesh;
}

nlohmann::json description() {
    return {
        {"camera_to_world", "identity: the camera is static and is the world"},
        {"head_pose", "head_to_camera: the face model's frame (docs/formats.md: metres, x right, y down, z forward, face toward -z) to the camera"},
        {"torso_pose", "torso_to_camera: the torso frame (origin at the torso joint, head-frame axes at rest) to the camera"},
        {"expression", "53 weights in the face model's expression order (ARKit names), 0..1; eyeLook* are 0 (gaze turns the eyeballs)"},
        {"gaze", "yaw_deg toward the subject's left (+x of the head frame), pitch_deg up, relative to the head; class: the eye-calibration grid point fixated (0..14, row by row from top left), absent in saccades; closed: both eyes more than half closed"},
        {"eye_closure", "[left, right] (the subject's), 0 open .. 1 closed; equal to eyeBlink_L, eyeBlink_R"},
        {"landmarks_3d", "68 points (iBUG order) in the camera frame, metres: the model's landmark vertices at this frame's weights and pose"},
        {"landmarks_2d", "their projections, pixels (centres at +0.5)"},
        {"landmarks_visible", "the rendered depth at the landmark's pixel is within 1 cm of the landmark and belongs to the head"},
        {"pupils_3d", "[left, right]: the cornea apex on each eyeball's optical axis, camera frame"},
        {"pupils_2d", "their projections"},
        {"masks", "foreground: 8-bit PNG, 255 where the actor (head, hair, body) was rendered"},
        {"mesh", "PLY (binary, camera frame, metres) of the posed actor as rendered (groundtruth/actor.json has its parts)"},
    };
}

}  // namespace

uint32_t frame_count(const StudioOptions& options) {
    if (options.frames) return options.frames;
    return uint32_t(std::lround(default_duration_s(options.scenario) * options.fps));
}

Result<StudioReport> write_synthetic_sequence(gpu::Context& context, const face::FaceModel& model, const StudioOptions& o) {
    const auto start = Clock::now();
    const uint32_t frames = frame_count(o);
    if (frames < 1 || frames > k_max_frames)
        return make_error(std::to_string(frames) + " frames (" +
                          (o.frames ? std::string("--frames") : "the scenario's duration at --fps") + ") is outside 1.." +
                          std::to_string(k_max_frames));
    if (!(o.fps > 0 && o.fps <= k_max_fps))
        return make_error("--fps " + std::to_string(o.fps) + " is outside (0, " + std::to_string(int(k_max_fps)) + "]");
    const Intrinsics& k = o.sensor.intrinsics;

    // The writer first: a bad --out fails before seconds of set-up.
    io::SequenceInfo info;
    info.sensor = o.sensor.description;
    io::CameraCalibration calibration{.pinhole = k};
    info.color = io::ColorStream{.width = k.width, .height = k.height, .calibration = calibration};
    info.depth = io::DepthStream{.width = k.width, .height = k.height, .encoding = io::DepthEncoding::png_u16,
                                 .unit_m = 0.001, .calibration = calibration};
    info.depth_to_color = glm::dmat4(1.0);
    info.provenance = {{"importer", "synth"}, {"seed", o.seed}, {"scenario", scenario_name(o.scenario)},
                       {"tool", "headon synth"}};
    info.groundtruth_description = description();
    auto writer = io::SequenceWriter::create(o.out, info, {.overwrite = o.overwrite});
    if (!writer) return writer.error();
    const std::filesystem::path partial = writer->partial_dir();
    std::error_code ec;
    for (const char* sub : {"groundtruth/masks", "groundtruth/meshes"}) {
        std::filesystem::create_directories(partial / sub, ec);
        if (ec) return make_error("cannot create " + (partial / sub).string() + ": " + ec.message());
    }

    const Actor actor = make_actor(o.seed, model.identity_count);
    const PosedFace face(model, actor.identity);
    const ActorGeometry geometry = build_actor_geometry(actor, face, k);
    const ActorTextures textures = paint_textures(actor, geometry, face, o.texture_scale_down);
    auto renderer = ActorRenderer::create(context, model, actor, geometry, textures, k);
    if (!renderer) return renderer.error();
    const std::vector<std::string> expression_names(model.target_names.begin() + model.identity_count, model.target_names.end());

    nlohmann::json actor_file = actor_json(actor);
    actor_file["format"] = "headon-synth-actor";
    actor_file["version"] = 1;
    actor_file["scenario"] = scenario_name(o.scenario);
    actor_file["frames"] = frames;
    actor_file["fps"] = o.fps;
    actor_file["sensor"] = sensor_json(o.sensor);
    actor_file["expression_names"] = expression_names;
    actor_file["skeleton"] = {{"frame", "head model frame at rest, metres"}, {"torso", vec3(geometry.skeleton.torso)},
                              {"neck", vec3(geometry.skeleton.neck)}, {"head", vec3(geometry.skeleton.head)}};
    nlohmann::json eyes = nlohmann::json::array();
    for (const EyeRig& e : geometry.eyes)
        eyes.push_back({{"centre", vec3(e.centre)}, {"radius_m", e.radius}, {"pupil_rest", vec3(e.pupil_rest)}, {"axis", vec3(e.axis)}});
    actor_file["eyes"] = {{"order", "[left, right] (the subject's)"}, {"rigs", eyes}};
    actor_file["mesh_parts"] = {{"skin", renderer.value()->triangle_count(Mesh::skin)}, {"mouth", renderer.value()->triangle_count(Mesh::mouth)},
                                {"eye_left", renderer.value()->triangle_count(Mesh::eye_left)},
                                {"eye_right", renderer.value()->triangle_count(Mesh::eye_right)},
                                {"lashes", renderer.value()->triangle_count(Mesh::lashes)},
                                {"hair", renderer.value()->triangle_count(Mesh::hair)},
                                {"body", renderer.value()->triangle_count(Mesh::body)},
                                {"order", "triangles of the PLY: skin, mouth, eye_left, eye_right, lashes, hair, body"}};
    if (auto ok = io::write_file_atomic(partial / "groundtruth/actor.json", actor_file.dump(2) + "\n"); !ok) return ok.error();

    StudioReport report;
    report.frames = frames;
    report.setup_seconds = ms_since(start) / 1000.0;
    ContactSheet sheet(frames, 4, std::string("headon synth --actor ") + std::to_string(o.seed) + " --scenario " +
                                      scenario_name(o.scenario) + "  (" + std::to_string(frames) + " frames, " +
                                      o.sensor.name + ")");
    const auto& landmark_vertices = model.landmarks.multi_pie_68;
    RenderedFrame rendered;
    FrameGeometry frame;
    std::vector<uint8_t> mask(size_t(k.width) * k.height);
    std::future<Result<void>> files;  // the previous frame's file writing
    auto wait_for_files = [&]() -> Result<void> { return files.valid() ? files.get() : Result<void>{}; };
    for (uint32_t i = 0; i < frames; ++i) {
        const FrameState state = animate(o.scenario, o.seed, i, frames, o.fps, expression_names, geometry.skeleton);
        auto t = Clock::now();
        frame.bones = bone_poses(state, geometry.skeleton);
        const glm::dmat3 gaze = gaze_rotation(state.gaze_yaw_deg, state.gaze_pitch_deg);
        for (size_t e = 0; e < 2; ++e) frame.eye_poses[e] = eye_pose(geometry.eyes[e], frame.bones.head, gaze);
        if (state.actor) {
            pose_hair(geometry.hair, face, state.expression, frame.bones.head, frame.hair_positions, frame.hair_normals);
            pose_body(geometry.body, face, state.expression, frame.bones, frame.body_positions, frame.body_normals);
        }
        report.pose_ms += ms_since(t);

        t = Clock::now();
        const bool want_mesh = state.actor && (i == 0 || o.all_meshes);
        if (auto ok = renderer.value()->render(state, frame, want_mesh, rendered); !ok)
            return make_error("frame " + std::to_string(i) + ": " + ok.error().reason);
        report.render_ms += ms_since(t);
        report.gpu_ms += renderer.value()->last_profile().total_ms();
        for (const auto& pass : renderer.value()->last_profile().passes) report.pass_ms[pass.name] += pass.ms;

        t = Clock::now();
        const uint64_t frame_key = hash(o.seed, uint64_t(o.scenario) + 1, i);
        io::WriterFrame out;
        out.timestamp_us = int64_t(std::llround(double(i) * 1e6 / o.fps));
        // Colour and depth noise side by side (each value is a hash of its key, so threads change nothing).
        auto colour_job = std::async(std::launch::async, [&] {
            return sense_colour(o.sensor, rendered.colour, k.width, k.height, frame_key);
        });
        Image<uint16_t> depth = sense_depth(o.sensor, rendered.depth, rendered.normal, frame_key);
        Image<glm::u8vec3> colour = colour_job.get();
        report.sensor_ms += ms_since(t);

        for (size_t p = 0; p < mask.size(); ++p)
            mask[p] = renderer.value()->is_actor(rendered.triangle[p]) ? 255 : 0;
        const std::string stem = frame_name(i);
        const std::string mask_file = "groundtruth/masks/" + stem + "_foreground.png";
        std::optional<io::TriangleMesh> mesh;
        std::string mesh_file;

        io::FrameGroundTruth& gt = out.groundtruth;
        gt.camera_to_world = glm::dmat4(1.0);
        gt.extra["masks"] = {{"foreground", mask_file}};
        std::vector<glm::dvec2> landmarks_2d, pupils_2d;
        if (state.actor) {
            gt.head_pose = io::HeadPose{.camera = "depth", .head_to_camera = frame.bones.head};
            gt.extra["torso_pose"] = {{"camera", "depth"}, {"torso_to_camera", io::rigid_rows_json(state.torso_to_camera)}};
            gt.extra["expression"] = state.expression;
            nlohmann::json gaze_json = {{"yaw_deg", state.gaze_yaw_deg}, {"pitch_deg", state.gaze_pitch_deg}};
            if (state.gaze_class >= 0) gaze_json["class"] = state.gaze_class;
            gaze_json["closed"] = state.eye_closure[0] > 0.5 && state.eye_closure[1] > 0.5;
            gt.extra["gaze"] = gaze_json;
            gt.extra["eye_closure"] = {state.eye_closure[0], state.eye_closure[1]};
            nlohmann::json l3 = nlohmann::json::array(), l2 = nlohmann::json::array(), visible = nlohmann::json::array();
            for (uint32_t v : landmark_vertices) {
                const glm::dvec3 p = glm::dvec3(frame.bones.head * glm::dvec4(face.position(v, state.expression), 1.0));
                const glm::dvec2 q = project(k, p);
                l3.push_back(vec3(p));
                l2.push_back(vec2(q));
                landmarks_2d.push_back(q);
                const int x = int(std::floor(q.x)), y = int(std::floor(q.y));
                bool seen = false;
                if (x >= 0 && y >= 0 && x < k.width && y < k.height) {
                    const size_t px = size_t(y) * k.width + x;
                    const uint32_t id = rendered.triangle[px];
                    const bool head = id >= renderer.value()->offset(Mesh::skin) && id < renderer.value()->offset(Mesh::hair);
                    seen = head && std::abs(double(rendered.depth.pixels[px]) - p.z) < 0.01;
                }
                visible.push_back(seen);
            }
            gt.extra["landmarks_3d"] = l3;
            gt.extra["landmarks_2d"] = l2;
            gt.extra["landmarks_visible"] = visible;
            nlohmann::json p3 = nlohmann::json::array(), p2 = nlohmann::json::array();
            for (size_t e = 0; e < 2; ++e) {
                const glm::dvec3 p = glm::dvec3(frame.eye_poses[e] * glm::dvec4(geometry.eyes[e].pupil_rest, 1.0));
                p3.push_back(vec3(p));
                p2.push_back(vec2(project(k, p)));
                pupils_2d.push_back(project(k, p));
            }
            gt.extra["pupils_3d"] = p3;
            gt.extra["pupils_2d"] = p2;
            if (want_mesh) {
                mesh_file = "groundtruth/meshes/" + stem + ".ply";
                mesh = actor_mesh(geometry, textures, rendered, frame);
                gt.extra["mesh"] = mesh_file;
            }
        }
        if (o.contact_sheet && sheet.wants(i)) sheet.add(i, double(i) / o.fps, colour, depth, landmarks_2d, pupils_2d);
        out.color = std::move(colour);
        out.depth = std::move(depth);
        // The files of frame i are encoded and written while frame i + 1 renders: one job at a
        // time, in frame order (the writer and OpenMesh's IO are not for concurrent use).
        if (auto ok = wait_for_files(); !ok) return ok.error();
        files = std::async(std::launch::async, [&, out = std::move(out), mask = mask, mask_file, mesh = std::move(mesh),
                                                mesh_file]() mutable -> Result<void> {
            const auto begin = Clock::now();
            if (auto ok = write_mask(partial / mask_file, mask, k.width, k.height); !ok) return ok.error();
            if (mesh)
                if (auto ok = io::write_ply(partial / mesh_file, *mesh); !ok) return ok.error();
            if (auto ok = writer->add_frame(std::move(out)); !ok) return ok.error();
            report.write_ms += ms_since(begin);
            return {};
        });
        if (o.progress) o.progress(i + 1, frames);
    }
    if (auto ok = wait_for_files(); !ok) return ok.error();
    if (auto ok = writer->finish(); !ok) return ok.error();
    if (o.contact_sheet)
        if (auto ok = sheet.write(*o.contact_sheet); !ok) return ok.error();
    report.seconds = ms_since(start) / 1000.0;
    for (double* v : {&report.render_ms, &report.gpu_ms, &report.pose_ms, &report.sensor_ms, &report.write_ms}) *v /= frames;
    for (auto& [name, ms] : report.pass_ms) ms /= frames;
    return report;
}

}  // namespace headon::synth
