#version 460
// The textured mesh raster pass (albedo texture, SH lighting): see mesh_vertex.glsl.
#define HEADON_RASTER_TEXTURED
#include "raster/mesh_vertex.glsl"
