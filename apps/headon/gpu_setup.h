#pragma once
// The GPU context every GPU subcommand opens from its --device / --validation options.
#include <memory>

#include "apps/headon/commands.h"
#include "engine/gpu/context.h"

namespace headon::cli {

// Prints the reason and returns null when no usable device is found; returns null at once, opening
// nothing, when an option was already refused (args.failed(): the caller's finish() exits with 2).
std::unique_ptr<gpu::Context> open_gpu(Args& args, const char* command);

}  // namespace headon::cli
