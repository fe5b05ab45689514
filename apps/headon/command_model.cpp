// `headon model convert --ict DIR_OR_TARBALL --out face_model.glb [--json FILE]`: converts the ICT
// Face Model into the engine's runtime file (compute/face/ict_convert.h), with progress, the
// self-check's maximum error and the file size.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/headon/commands.h"
#include "apps/headon/progress.h"
#include "compute/face/ict_convert.h"
#include "engine/io/atomic_file.h"

namespace headon::cli {

namespace {

void print_model_help() {
    std::puts(
        "usage: headon model convert --ict DIR_OR_TARBALL --out face_model.glb [--json FILE]\n"
        "  --ict PATH    ICT-FaceKit: the repository folder, its FaceXModel folder, or a .tar.xz of it\n"
        "                (here: ../shared/assets/ict-facekit.tar.xz)\n"
        "  --out FILE    the glTF 2.0 binary to write (docs/formats.md, \"face_model.glb\")\n"
        "  --json FILE   write max_error_m, file_bytes, seconds and the mesh's counts");
}

int run_model_convert(Args& args) {
    auto input = args.value("--ict");
    auto output = args.value("--out");
    auto json_path = args.value("--json");
    if (!args.finish("model convert")) return 2;
    if (!input || !output) {
        std::fprintf(stderr, "headon model convert: --ict and --out are required\n");
        print_model_help();
        return 2;
    }
    // One line per stage; the OBJ files read share one progress line (apps/headon/progress.h).
    Progress reading("reading OBJ files", 0);
    auto progress = [&reading](const face::IctProgress& p) {
        if (p.stage == "reading") {
            reading.set_total(p.total);
            reading.update(p.done, "%s", p.file.c_str());
        } else {
            reading.end_line();
            std::fprintf(stderr, "%s %s\n", p.stage.c_str(), p.file.c_str());
        }
    };
    auto report = face::convert_ict({.input = *input, .output = *output, .progress = progress});
    reading.end_line();
    if (!report) {
        std::fprintf(stderr, "headon model convert: %s\n", report.error().reason.c_str());
        return 1;
    }
    const face::IctConvertReport& r = *report;
    std::printf("wrote %s: %.1f MB (%llu bytes)\n", r.output.c_str(), double(r.file_bytes) / 1e6,
                static_cast<unsigned long long>(r.file_bytes));
    std::printf("  %u model vertices (%u with UV-seam copies), %u polygons -> %u triangles\n", r.model_vertices,
                r.render_vertices, r.polygons, r.triangles);
    std::printf("  %u identity + %u expression morph targets, snorm16 deltas\n", r.identity_targets,
                r.expression_targets);
    std::printf("  self-check against the OBJ files: max error %.6f mm (%s, vertex %u), bound %.6f mm, limit 0.05 mm\n",
                r.max_error_m * 1e3, r.worst_shape.c_str(), r.worst_vertex, r.quantisation_bound_m * 1e3);
    if (!r.skipped_files.empty()) {
        std::printf("  skipped (not in vertex_indices.json's expressions):");
        for (const auto& f : r.skipped_files) std::printf(" %s", f.c_str());
        std::printf("\n");
    }
    std::printf("  %.1f s\n", r.seconds);
    if (json_path) {
        nlohmann::json out = {{"output", r.output.string()},
                              {"file_bytes", r.file_bytes},
                              {"max_error_m", r.max_error_m},
                              {"worst_shape", r.worst_shape},
                              {"worst_vertex", r.worst_vertex},
                              {"quantisation_bound_m", r.quantisation_bound_m},
                              {"model_vertices", r.model_vertices},
                              {"render_vertices", r.render_vertices},
                              {"polygons", r.polygons},
                              {"triangles", r.triangles},
                              {"identity_targets", r.identity_targets},
                              {"expression_targets", r.expression_targets},
                              {"skipped_files", r.skipped_files},
                              {"seconds", r.seconds}};
        if (auto ok = io::write_file_atomic(*json_path, out.dump(2) + "\n"); !ok) {
            std::fprintf(stderr, "headon model convert: %s\n", ok.error().reason.c_str());
            return 1;
        }
    }
    return 0;
}

}  // namespace

int run_model(Args& args) {
    // The subcommand is the first word after `model`; Args sees it as a bare item.
    if (args.flag("convert")) return run_model_convert(args);
    const bool help = args.flag("--help");
    print_model_help();
    return help ? 0 : 2;
}

}  // namespace headon::cli
