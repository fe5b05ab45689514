#version 460
// The untextured mesh raster pass (headlight-grey colour): see mesh_vertex.glsl.
#include "raster/mesh_vertex.glsl"
