// `headon transfer --proxy MESH.ply --fit FIT.json [--face-model FILE] [--sequence BODY --groundtruth]
//                  [--json FILE] [--mesh-out DEFORMED.ply --expression NAME=W[,NAME=W…]]`
// One stage of the calibration, runnable alone (issue 9 item 4): the fitted face model's expression
// displacements carried onto the proxy (compute/transfer), with the region masks, measured against
// the synthetic studio's ground truth. The fit is what `headon fit-face --json` wrote for this proxy.
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "compute/facefit/face_fit_eval.h"
#include "compute/facefit/fit_file.h"
#include "compute/transfer/transfer.h"
#include "compute/transfer/transfer_eval.h"
#include "engine/io/atomic_file.h"
#include "engine/io/mesh_file.h"
#include "engine/io/sequence.h"
#include "engine/io/tum_trajectory.h"
#include "engine/util/quoted.h"

namespace headon::cli {

namespace {

void print_transfer_help() {
    std::puts(
        "usage: headon transfer --proxy MESH.ply --fit FIT.json [options]\n"
        "  --proxy MESH.ply         the proxy (`headon reconstruct`), with normals; MESH.poses.txt beside it for --groundtruth\n"
        "  --fit FIT.json           the face fit to that proxy (`headon fit-face --json`)\n"
        "  --face-model FILE        the converted face model (else --ict TARBALL is converted, ~20 s)\n"
        "  --max-distance-mm D      model and proxy agree within D mm, 0.5 .. 50 (default 5)\n"
        "  --feather-mm F           the displacements fade in over F mm from the region's border, 0 .. 100 (default 10)\n"
        "  --sequence BODY          the body sequence the proxy was fused from (for --groundtruth)\n"
        "  --groundtruth            compare with the synthetic studio's truth (docs/accuracy.md \"Blendshape transfer\")\n"
        "  --json FILE              counts, timings and, with --groundtruth, the errors\n"
        "  --mesh-out DEFORMED.ply  the proxy deformed to --expression, its vertex colours the face (red),\n"
        "                           eye (green) and mouth-interior (blue) masks\n"
        "  --expression N=W[,N=W]   expression weights over the fitted rest expression (default jawOpen=1)\n"
        "  --device D --validation");
}

// "jawOpen=1,mouthSmile_L=0.5" → weights over `rest`; an error names the option's bad part.
Result<std::vector<double>> parse_expression(const std::string& text, const face::FaceModel& model,
                                             std::vector<double> weights) {
    std::stringstream items(text);
    std::string item;
    while (std::getline(items, item, ',')) {
        const size_t eq = item.find('=');
        const std::string name = item.substr(0, eq);
        const int index = model.target_index(name);
        if (eq == std::string::npos || index < int(model.identity_count))
            return make_error("--expression: '" + item + "' is not NAME=WEIGHT with an expression of the face model");
        double w = 0;
        if (parse_number(item.substr(eq + 1), NumberRange::closed(-1, 2), w) != NumberCheck::ok)
            return make_error("--expression: the weight in '" + item + "' is not a number in -1 .. 2");
        weights[size_t(index) - model.identity_count] = w;
    }
    return weights;
}

// The sequence frame of the proxy's first pose (the proxy lives in that frame's camera).
Result<size_t> proxy_frame_of(const io::Sequence& sequence, const std::filesystem::path& proxy_path) {
    const std::filesystem::path poses_path = std::filesystem::path(proxy_path).replace_extension(".poses.txt");
    auto poses = io::read_tum_trajectory(poses_path);
    if (!poses) return poses.error();
    const auto matched = io::poses_at_times(*poses, io::frame_times_us(sequence));
    for (size_t f = 0; f < matched.size(); ++f)
        if (matched[f]) return f;
    return make_error(quoted(poses_path) + " has no pose at a timestamp of " + quoted(sequence.dir) +
                      ": the proxy was fused from another sequence");
}

}  // namespace

int run_transfer(Args& args) {
    if (args.flag("--help")) {
        print_transfer_help();
        return 0;
    }
    auto proxy_path = args.value("--proxy");
    auto fit_path = args.value("--fit");
    auto face_model_path = args.value("--face-model");
    const std::filesystem::path ict =
        args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto sequence_dir = args.value("--sequence");
    auto json_path = args.value("--json");
    auto mesh_out = args.value("--mesh-out");
    const std::string expression_text = args.value("--expression").value_or("jawOpen=1");
    transfer::TransferParams params;
    params.max_distance_m = float(args.number("--max-distance-mm", 5.0, NumberRange::closed(0.5, 50, "mm")) / 1000.0);
    params.feather_m = float(args.number("--feather-mm", 10.0, NumberRange::closed(0, 100, "mm")) / 1000.0);
    params.search_radius_m = std::max(params.search_radius_m, 2.0f * params.max_distance_m);
    const bool groundtruth = args.flag("--groundtruth");
    auto gpu = open_gpu(args, "transfer");
    if (!args.finish("transfer")) return 2;
    if (!proxy_path || !fit_path) {
        std::fprintf(stderr, "headon transfer: --proxy MESH.ply and --fit FIT.json are required\n");
        print_transfer_help();
        return 2;
    }
    if (groundtruth && !sequence_dir) {
        std::fprintf(stderr, "headon transfer: --groundtruth needs --sequence BODY (the proxy's body sequence)\n");
        return 2;
    }
    if (!gpu) return 1;
    auto fail = [](const std::string& reason) {
        std::fprintf(stderr, "headon transfer: %s\n", reason.c_str());
        return 1;
    };
    const auto start = std::chrono::steady_clock::now();
    auto seconds_since = [](std::chrono::steady_clock::time_point t) {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };

    auto proxy = io::read_ply(*proxy_path);
    if (!proxy) return fail(proxy.error().reason);
    if (proxy->normals.size() != proxy->positions.size())
        return fail("the proxy " + quoted(std::filesystem::path(*proxy_path)) + " has no vertex normals");
    std::optional<io::Sequence> sequence;
    size_t proxy_frame = 0;
    if (sequence_dir) {
        auto opened = io::open_sequence(*sequence_dir);
        if (!opened) return fail(opened.error().reason);
        sequence = std::move(*opened);
        auto frame = proxy_frame_of(*sequence, *proxy_path);
        if (!frame) return fail(frame.error().reason);
        proxy_frame = *frame;
    }
    auto model = load_or_convert_face_model(face_model_path, ict, "transfer");
    if (!model) return fail(model.error().reason);
    auto fit_file = facefit::read_face_fit(*fit_path, *model);
    if (!fit_file) return fail(fit_file.error().reason);
    const facefit::FaceFitResult* fit = &fit_file->fit;
    auto weights = parse_expression(expression_text, *model, fit->expression);
    if (!weights) {
        std::fprintf(stderr, "headon transfer: %s\n", weights.error().reason.c_str());
        return 2;
    }
    auto model_gpu = face::FaceModelGpu::create(*gpu, *model);
    if (!model_gpu) return fail(model_gpu.error().reason);

    const auto transfer_start = std::chrono::steady_clock::now();
    auto result = transfer::transfer_blendshapes(*gpu, *model, *model_gpu, *proxy, *fit, params);
    if (!result) return fail(result.error().reason);
    const double transfer_s = seconds_since(transfer_start);
    auto mask_count = [&](const char* name) {
        size_t count = 0;
        for (float m : result->masks.at(name)) count += m > 0.5f ? 1 : 0;
        return count;
    };
    std::printf("transfer: %u proxy vertices, %u agree with the fitted model, %u in the face region (%u feathered), "
                "%zu morphed; masks > 0.5: eye_left %zu, eye_right %zu, mouth_interior %zu; GPU %.1f ms, %.2f s\n",
                result->proxy_vertices, result->kept, result->region, result->feathered, result->morphs.vertices.size(),
                mask_count("eye_left"), mask_count("eye_right"), mask_count("mouth_interior"), result->gpu_ms, transfer_s);
    nlohmann::json json = {{"proxy_vertices", result->proxy_vertices},
                           {"agreeing_vertices", result->kept},
                           {"region_vertices", result->region},
                           {"feathered_vertices", result->feathered},
                           {"morphed_vertices", result->morphs.vertices.size()},
                           {"targets", result->morphs.target_count()},
                           {"mask_vertices",
                            {{"eye_left", mask_count("eye_left")},
                             {"eye_right", mask_count("eye_right")},
                             {"mouth_interior", mask_count("mouth_interior")}}},
                           {"gpu_ms", result->gpu_ms},
                           {"max_distance_mm", params.max_distance_m * 1000.0},
                           {"feather_mm", params.feather_m * 1000.0}};
    for (const auto& [pass, ms] : result->pass_ms) json["pass_ms"][pass] = ms;

    if (groundtruth) {
        auto truth = facefit::load_face_fit_truth(*sequence, proxy_frame, proxy_frame);
        if (!truth) return fail(truth.error().reason);
        const transfer::TransferErrors e = transfer::evaluate_transfer(
            *model, *proxy, *result, *truth, params, {"jawOpen", "mouthSmile_L", "eyeBlink_L"});
        std::vector<const transfer::TargetError*> worst;
        for (const auto& t : e.targets) worst.push_back(&t);
        std::sort(worst.begin(), worst.end(), [](auto* a, auto* b) { return a->mean_mm > b->mean_mm; });
        std::printf("ground truth: %u vertices evaluated (%u at full weight); Δ error %.3f mm mean, %.3f mm p95 "
                    "(mean over targets), %.1f %% of the true displacement; feathered %.3f mm; coverage %.3f (%.3f of the "
                    "points the proxy reaches); proxy to true face %.2f mm\n",
                    e.evaluated, e.interior, e.delta_mean_mm, e.delta_p95_mm, 100.0 * e.delta_relative,
                    e.delta_feathered_mean_mm, e.coverage, e.coverage_reached, e.rest_mean_mm);
        for (size_t k = 0; k < worst.size() && k < 3; ++k)
            std::printf("  worst %-18s %.3f mm mean, %.3f p95 (true displacement %.2f mm mean)\n", worst[k]->name.c_str(),
                        worst[k]->mean_mm, worst[k]->p95_mm, worst[k]->true_mean_mm);
        for (const auto& d : e.deformed)
            std::printf("  %-18s deformed proxy %.2f mm from the true face (undeformed %.2f) over %u moving vertices\n",
                        d.name.c_str(), d.deformed_mm, d.undeformed_mm, d.moving_vertices);
        json["transfer_delta_error_mm"] = e.delta_mean_mm;
        json["transfer_delta_p95_mm"] = e.delta_p95_mm;
        json["transfer_delta_relative"] = e.delta_relative;
        json["transfer_delta_error_feathered_mm"] = e.delta_feathered_mean_mm;
        json["transfer_coverage"] = e.coverage;
        json["transfer_coverage_reached"] = e.coverage_reached;
        json["transfer_evaluated_vertices"] = e.evaluated;
        json["transfer_interior_vertices"] = e.interior;
        json["proxy_to_true_face_mm"] = e.rest_mean_mm;
        for (size_t k = 0; k < worst.size() && k < 3; ++k)
            json["transfer_worst_targets"].push_back({{"name", worst[k]->name}, {"mean_mm", worst[k]->mean_mm},
                                                      {"p95_mm", worst[k]->p95_mm}, {"true_mean_mm", worst[k]->true_mean_mm}});
        for (const auto& t : e.targets) json["transfer_target_error_mm"][t.name] = t.mean_mm;
        for (const auto& d : e.deformed) {
            json["deformed_error_mm"][d.name] = {
                {"deformed", d.deformed_mm}, {"undeformed", d.undeformed_mm}, {"moving_vertices", d.moving_vertices}};
            // Flat copies (deformed_jaw_open_mm, …) for checks that read top-level numbers.
            std::string snake;
            for (char ch : d.name) {
                if (std::isupper(static_cast<unsigned char>(ch)) && !snake.empty() && snake.back() != '_') snake += '_';
                snake += char(std::tolower(static_cast<unsigned char>(ch)));
            }
            json["deformed_" + snake + "_mm"] = d.deformed_mm;
            json["undeformed_" + snake + "_mm"] = d.undeformed_mm;
        }
    }
    if (mesh_out) {
        io::TriangleMesh deformed = *proxy;
        deformed.positions = transfer::deform(proxy->positions, result->morphs, *weights);
        deformed.normals.clear();  // the rest shape's normals no longer fit
        deformed.colors.resize(deformed.positions.size());
        for (size_t v = 0; v < deformed.positions.size(); ++v) {
            auto byte = [](float m) { return uint8_t(std::lround(255.0f * std::clamp(m, 0.0f, 1.0f))); };
            deformed.colors[v] = {byte(result->masks.at("face")[v]),
                                  byte(std::max(result->masks.at("eye_left")[v], result->masks.at("eye_right")[v])),
                                  byte(result->masks.at("mouth_interior")[v])};
        }
        if (auto ok = io::write_ply(*mesh_out, deformed); !ok) return fail(ok.error().reason);
    }
    json["seconds"] = {{"transfer", transfer_s}, {"total", seconds_since(start)}};
    if (json_path)
        if (auto ok = io::write_file_atomic(*json_path, json.dump(2) + "\n"); !ok) return fail(ok.error().reason);
    return 0;
}

}  // namespace headon::cli
