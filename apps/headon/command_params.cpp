// `headon params --groundtruth SEQDIR --rig RIGDIR --out FILE.jsonl`
// The studio's ground truth of a sequence as render parameters on the rig's skeleton
// (compute/vbr/groundtruth_params.h), and how far the rig's chain is from reproducing the head.
#include <cstdio>

#include "apps/headon/commands.h"
#include "compute/vbr/render_session.h"
#include "engine/io/rig_bundle.h"
#include "engine/util/quoted.h"
#include "engine/util/statistics.h"

namespace headon::cli {

int run_params(Args& args) {
    const bool help = args.flag("--help");
    auto seq_dir = args.value("--groundtruth"), rig_dir = args.value("--rig"), out = args.value("--out");
    if (!args.finish("params")) return 2;
    if (help || !seq_dir || !rig_dir || !out) {
        std::puts("usage: headon params --groundtruth SEQDIR --rig RIGDIR --out FILE.jsonl\n"
                  "  the studio's truth of SEQDIR as render parameters (docs/formats.md \"Render parameters\"), related\n"
                  "  to the rig by rig.json's groundtruth_rest (the truth of its body frame 0)");
        return help ? 0 : 2;
    }
    const auto fail = [](const std::string& reason) { return std::fprintf(stderr, "headon params: %s\n", reason.c_str()), 1; };
    auto rig = io::open_rig_bundle(*rig_dir);
    if (!rig) return fail(rig.error().reason);
    auto seq = io::open_sequence(*seq_dir, {.check_image_headers = false});
    if (!seq) return fail(seq.error().reason);
    std::vector<double> residual_m;
    auto params = vbr::rig_params_from_groundtruth(*rig, *seq, &residual_m);
    if (!params) return fail(params.error().reason);
    if (auto written = vbr::write_render_params(*out, *params); !written) return fail(written.error().reason);
    std::vector<double> mm;
    for (double r : residual_m) mm.push_back(1000.0 * r);
    std::printf("params: %zu frames → %s; head translation the rig's chain cannot reach: mean %.3f mm, median %.3f, max %.3f\n",
                params->size(), quoted(std::filesystem::path(*out)).c_str(), mean(mm), median(mm), quantile(mm, 1.0));
    return 0;
}

}  // namespace headon::cli
