#pragma once
// CPU reference of the push–pull field extension, in double: the semantics stated in
// field_extension.h, step by step, so the passes can be checked against it.
#include <vector>

#include <glm/glm.hpp>

#include "compute/vbr/field_extension.h"

namespace headon::vbr::reference {

// One level of every layer, same layout as the field.
struct FieldLevel {
    uint32_t width = 0, height = 0, layers = 1;
    std::vector<glm::dvec4> values;
    const glm::dvec4& at(uint32_t layer, uint32_t x, uint32_t y) const {
        return values[(size_t(layer) * height + y) * width + x];
    }
};

// Levels P_0 … P_L of the pull (P_0 = the input with w clamped to [0, 1]).
std::vector<FieldLevel> pull_levels(const std::vector<glm::dvec4>& field, const FieldExtent& extent);

// The whole extension: the filled level F_0. Precondition: check_field(extent, field.size()).
std::vector<glm::dvec4> extend_field(const std::vector<glm::dvec4>& field, const FieldExtent& extent);

}  // namespace headon::vbr::reference
