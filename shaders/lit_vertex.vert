#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"
#include "blinn_phong.glsl"

// Reduced detail (CPU devices such as lavapipe): the three lights evaluated per vertex
// and the colour interpolated (Gouraud). On lavapipe lighting every fragment costs
// more than half of a frame, lighting every vertex next to nothing; the tessellations
// are fine enough that the image stays within the reference tests' tolerance
// (docs/PERFORMANCE.md). Faces are culled from behind, so the vertex normal is the one
// seen.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(location = 0) out vec3 vertex_color;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    vec3 n = normalize(transpose(inverse(mat3(draw.model))) * in_normal);
    vertex_color = blinn_phong(world.xyz, n);
    gl_Position = frame.view_proj * world;
}
