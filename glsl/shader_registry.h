#pragma once
// Embedded SPIR-V, keyed by "<stage>/<name>" (the path under glsl/ without extension).
#include <cstdint>
#include <span>
#include <string_view>

namespace headon::shaders {

// Empty span when no such shader was compiled in.
std::span<const uint32_t> find(std::string_view name);
// The same shader compiled without optimisation, which keeps its OpNames: only for naming its
// bindings in diagnostics (the optimised module is the one pipelines run and are reflected from).
std::span<const uint32_t> find_named(std::string_view name);

}  // namespace headon::shaders
