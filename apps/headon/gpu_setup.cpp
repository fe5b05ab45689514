#include "apps/headon/gpu_setup.h"

#include <cstdio>

namespace headon::cli {

std::unique_ptr<gpu::Context> open_gpu(Args& args, const char* command) {
    gpu::ContextOptions options;
    if (auto device = args.value("--device")) options.device_selector = *device;
    options.validation = args.flag("--validation");
    if (args.failed()) return nullptr;  // a refused option was reported: no device work before exit status 2
    auto context = gpu::Context::create(options);
    if (!context) {
        std::fprintf(stderr, "headon %s: %s\n", command, context.error().reason.c_str());
        return nullptr;
    }
    return std::move(*context);
}

}  // namespace headon::cli
