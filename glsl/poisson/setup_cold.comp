#version 460
// poisson.setup: the system and a cold start (u = source inside the region). See setup.glsl.
#include "poisson/setup.glsl"
