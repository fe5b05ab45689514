#version 460
// The coverage-only variant of the mesh raster pass (RasterView::coverage_only): just which
// triangle covers each pixel and where on it — what video-based rendering reads — without the
// shaded colour, depth and normal targets, whose writes cost most of the pass on lavapipe.
// Same vertex stage (mesh_vertex.glsl), so ids and barycentrics equal the full pass's.
// Every output of the vertex stage is declared (and only two are read), so none goes unconsumed.
layout(location = 0) in vec3 camera_point;
layout(location = 1) in vec2 barycentric;
layout(location = 2) flat in uint triangle_id;
layout(location = 3) flat in vec3 face_normal;
layout(location = 4) in vec3 vertex_normal;

layout(location = 0) out uint out_triangle;     // R32UI
layout(location = 1) out vec2 out_barycentric;  // RG32F

void main() {
    out_triangle = triangle_id;
    out_barycentric = barycentric;
}
