#version 460
// poisson.setup: the system and a warm start (u = source + the previous frame's correction
// where that frame solved the pixel, else source). See setup.glsl.
#define WARM_START 1
#include "poisson/setup.glsl"
