// `headon devices`: every Vulkan device, whether HeadOn can use it, and which one it would pick.
#include <cstdio>

#include "apps/headon/commands.h"
#include "engine/gpu/context.h"

namespace headon::cli {

int run_devices(Args& args) {
    if (args.flag("--help")) {
        std::puts("usage: headon devices\n"
                  "  cameras and sensors found, then every Vulkan device: type, API version, memory, subgroup size,\n"
                  "  whether HeadOn can use it (and why not), and which one a GPU command picks without --device");
        return 0;
    }
    if (!args.finish("devices")) return 2;
    print_capture_devices();  // cameras and sensors first (devices_capture.cpp)
    auto devices = gpu::list_devices();
    if (!devices) {
        std::fprintf(stderr, "headon devices: %s\n", devices.error().reason.c_str());
        return 1;
    }
    if (devices->empty()) {
        std::fprintf(stderr, "headon devices: no Vulkan device found (is mesa-vulkan-drivers installed?)\n");
        return 1;
    }
    std::printf("%-5s %-36s %-10s %-9s %-10s %-8s %s\n", "index", "name", "type", "vulkan", "memory", "subgroup",
                "status");
    for (const auto& d : *devices) {
        char api[32];
        std::snprintf(api, sizeof(api), "%u.%u.%u", VK_API_VERSION_MAJOR(d.api_version),
                      VK_API_VERSION_MINOR(d.api_version), VK_API_VERSION_PATCH(d.api_version));
        std::printf("%-5u %-36s %-10s %-9s %7.1f GiB %-8u %s\n", d.index, d.name.c_str(), d.type.c_str(), api,
                    double(d.device_local_bytes) / double(1ull << 30), d.subgroup_size,
                    d.suitable ? "ok" : d.unsuitable_reason.c_str());
        std::printf("      driver: %s; timestamp period %.3g ns; max workgroup %u\n", d.driver.c_str(),
                    d.timestamp_period_ns, d.max_workgroup_invocations);
    }
    return 0;
}

}  // namespace headon::cli
