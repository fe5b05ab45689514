#pragma once
// Checks for Vulkan calls. Set-up code turns a failed VkResult into an Error (result.h); calls inside
// the frame loop that "cannot fail" abort with a message naming the call: no exceptions and
// no error paths inside the frame loop.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <vulkan/vulkan.h>

#include "engine/util/result.h"

namespace headon::gpu {

const char* vk_result_name(VkResult result);

[[noreturn]] inline void vk_fatal(const char* what, VkResult result) {
    std::fprintf(stderr, "headon: fatal Vulkan error in %s: %s\n", what, vk_result_name(result));
    std::abort();
}

inline Error vk_error(const std::string& what, VkResult result) {
    return make_error(what + " failed: " + vk_result_name(result), int32_t(result));
}

}  // namespace headon::gpu

#define HEADON_VK_OR_ABORT(call)                                          \
    do {                                                                  \
        VkResult headon_vk_result_ = (call);                              \
        if (headon_vk_result_ != VK_SUCCESS) ::headon::gpu::vk_fatal(#call, headon_vk_result_); \
    } while (0)

#define HEADON_VK_OR_RETURN(call, what)                                   \
    do {                                                                  \
        VkResult headon_vk_result_ = (call);                              \
        if (headon_vk_result_ != VK_SUCCESS) return ::headon::gpu::vk_error(what, headon_vk_result_); \
    } while (0)
