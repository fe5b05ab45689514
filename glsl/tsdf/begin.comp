#version 460
// tsdf.begin: a new frame's allocation starts with an empty touched list (the block count and the
// overflow bits carry over).
#include "common/tsdf_interface.h"

layout(local_size_x = 1) in;
layout(std430, binding = 0) buffer Counters { TsdfCounters counters; };

void main() { counters.touched = 0u; }
