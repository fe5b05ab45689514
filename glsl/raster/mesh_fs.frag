#version 460
// The untextured mesh raster pass (headlight-grey colour): see mesh_fragment.glsl.
#include "raster/mesh_fragment.glsl"
