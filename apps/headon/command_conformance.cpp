// `headon conformance [--json FILE] [--data DIR] [--face-model FILE | --ict TARBALL]`: every GPU
// kernel against its CPU reference, on a synthetic scene, real Kinect frames and the face model;
// a table, optional JSON, non-zero exit on failure. Without --face-model the ICT tarball is
// converted into a temporary folder first (about 20 s on lavapipe's machine).
#include <cstdio>
#include <filesystem>
#include <optional>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/face_model_source.h"
#include "apps/headon/gpu_setup.h"
#include "compute/body/body_conformance.h"
#include "compute/vbr/vbr_conformance.h"
#include "compute/conformance/inputs.h"
#include "compute/face/face_conformance.h"
#include "compute/facefit/facefit_conformance.h"
#include "compute/facetrack/track_conformance.h"
#include "compute/transfer/transfer_conformance.h"
#include "compute/face/face_model_file.h"
#include "compute/face/ict_convert.h"
#include "compute/depth/depth_conformance.h"
#include "compute/depth/registration.h"
#include "compute/icp/icp_conformance.h"
#include "compute/raster/raster_conformance.h"
#include "compute/mesh/mesh_conformance.h"
#include "compute/tsdf/tsdf_conformance.h"
#include "compute/vbr/field_extension_conformance.h"
#include "compute/gaze/gaze_conformance.h"
#include "compute/poisson/poisson_conformance.h"
#include "compute/reenact/eye_conformance.h"
#include "compute/reenact/reenact_conformance.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

int run_conformance(Args& args) {
    if (args.flag("--help")) {
        std::puts("usage: headon conformance [--json FILE] [--data DIR] [--face-model FILE | --ict TARBALL]\n"
                  "  every GPU kernel against its CPU reference: a table, exit status 1 if any check fails\n"
                  "  --data DIR         7-Scenes frames for the real-data checks (default ../shared/data/rgbd/7scenes_redkitchen)\n"
                  "  --face-model FILE  the converted face model (else --ict TARBALL is converted first, ~20 s)\n"
                  "  --json FILE        every check's errors, tolerance and result\n"
                  "  --device D --validation");
        return 0;
    }
    auto json_path = args.value("--json");
    std::filesystem::path data =
        args.value("--data").value_or(std::string(HEADON_SHARED_DIR) + "/data/rgbd/7scenes_redkitchen");
    auto face_model_path = args.value("--face-model");
    std::filesystem::path ict = args.value("--ict").value_or(std::string(HEADON_SHARED_DIR) + "/assets/ict-facekit.tar.xz");
    auto gpu = open_gpu(args, "conformance");
    if (!args.finish("conformance")) return 2;
    if (!gpu) return 1;
    graph::TransientPool pool(*gpu);

    std::vector<conformance::Check> checks;
    auto add = [&](std::vector<conformance::Check> more) { checks.insert(checks.end(), more.begin(), more.end()); };

    auto inputs = conformance::load_inputs(data);
    if (!inputs) {
        std::fprintf(stderr, "headon conformance: real-data checks need a 7-Scenes folder (--data DIR): %s\n",
                     inputs.error().reason.c_str());
        return 1;
    }
    for (const icp::ConformancePair* pair : {&inputs->synthetic, &inputs->real}) {
        add(depth::check_depth_kernels(*gpu, pool, pair->target));
        add(depth::check_registration(*gpu, pool, pair->target));
        add(icp::check_icp_kernels(*gpu, pool, *pair));
    }
    add(icp::check_icp_kernels(*gpu, pool, inputs->synthetic_large_motion));
    checks.push_back(icp::check_icp_degenerate(*gpu, pool));
    add(raster::check_raster(*gpu, pool));  // synthetic meshes: needs no data
    for (const icp::ConformancePair* pair : {&inputs->synthetic, &inputs->real})
        add(tsdf::check_tsdf_kernels(*gpu, pool, *pair));
    for (const icp::ConformancePair* pair : {&inputs->synthetic, &inputs->real})
        add(mesh::check_mesh_kernels(*gpu, pool, pair->target));

    auto model = load_or_convert_face_model(face_model_path, ict, "conformance");
    if (!model) {
        std::fprintf(stderr, "headon conformance: face kernels need a model: %s\n", model.error().reason.c_str());
        return 1;
    }
    add(face::check_face_kernels(*gpu, pool, *model));
    add(facefit::check_facefit_kernels(*gpu, pool, *model));
    add(facetrack::check_facetrack_kernels(*gpu, pool, *model));
    add(transfer::check_transfer_kernels(*gpu, pool, *model));
    add(body::check_body_kernels(*gpu, pool));  // a synthetic rig: needs no data
    add(vbr::check_field_extension(*gpu, pool));  // synthetic fields: needs no data
    add(vbr::check_vbr_kernels(*gpu, pool));      // the same synthetic rig as body's
    add(gaze::check_gaze_kernels(*gpu, pool));    // procedural eye images: needs no data
    add(poisson::check_poisson_kernels(*gpu, pool));  // seeded mouth/eye scenes: needs no data
    add(reenact::check_reenact_kernels(*gpu, pool));  // procedural mouths: needs no data
    add(reenact::check_eye_warp(*gpu, pool));         // procedural eye textures and poses: needs no data

    int failed = 0;
    std::printf("%-48s %12s %12s %12s %-10s %s\n", "check", "max_err", "rms_err", "tolerance", "unit", "result");
    for (const auto& c : checks) {
        failed += c.passed ? 0 : 1;
        std::printf("%-48s %12.3g %12.3g %12.3g %-10s %s%s%s\n", c.name.c_str(), c.max_err, c.rms_err, c.tolerance,
                    c.unit.c_str(), c.passed ? "pass" : "FAIL", c.detail.empty() ? "" : "  ", c.detail.c_str());
    }
    uint32_t validation = gpu->validation_message_count();
    if (validation) {
        std::printf("validation: %u message(s) — counted as a failure\n", validation);
        ++failed;
    }
    std::printf("%zu checks on %s: %zu passed, %d failed\n", checks.size(), gpu->info().name.c_str(),
                checks.size() - size_t(failed > int(checks.size()) ? checks.size() : size_t(failed)), failed);

    if (json_path) {
        nlohmann::json out;
        out["device"] = gpu->info().name;
        out["checks"] = nlohmann::json::array();
        for (const auto& c : checks)
            out["checks"].push_back({{"name", c.name},
                                     {"max_err", std::isfinite(c.max_err) ? c.max_err : 1e300},
                                     {"rms_err", std::isfinite(c.rms_err) ? c.rms_err : 1e300},
                                     {"tolerance", c.tolerance},
                                     {"unit", c.unit},
                                     {"passed", c.passed}});
        out["validation_messages"] = validation;
        out["failed"] = failed;
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon conformance: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return failed ? 1 : 0;
}

}  // namespace headon::cli
