#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"
#include "blinn_phong.glsl"
#include "spark_lights.glsl"

// lit_vertex.vert plus the spark's lights (ex5a to ex5c with the glow on), summed at
// each vertex: per fragment, sixteen lights cost more on lavapipe than the rest of the
// frame.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(location = 0) out vec3 vertex_color;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    vec3 n = normalize(transpose(inverse(mat3(draw.model))) * in_normal);
    vertex_color = blinn_phong(world.xyz, n) + draw.diffuse.rgb * spark_light(world.xyz, n);
    gl_Position = frame.view_proj * world;
}
