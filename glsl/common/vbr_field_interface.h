// Push constants of the push–pull field extension (compute/vbr/field_extension ↔ glsl/vbr/field_*).
#ifndef HEADON_VBR_FIELD_INTERFACE_H
#define HEADON_VBR_FIELD_INTERFACE_H
#include "common/shared_types.h"

HEADON_SHADER_NAMESPACE_BEGIN

// One pyramid step: the finer level (fine_*) and the coarser one (coarse_*), both `layers` deep.
struct FieldLevelPush {
    uint fine_width;
    uint fine_height;
    uint coarse_width;
    uint coarse_height;
    uint layers;
    uint coarse_is_top;  // push: the coarser level is the last pulled one, read as F_L (w → 0 or 1)
    uint pad0, pad1;
};
HEADON_CHECK_SIZE(FieldLevelPush, 32);

HEADON_SHADER_NAMESPACE_END

#endif
