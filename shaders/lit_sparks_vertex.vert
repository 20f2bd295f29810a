#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"
#include "spark_lights.glsl"

// lit.vert plus the spark's lights summed at each vertex (reduced detail: on lavapipe
// sixteen lights per fragment cost more than the rest of the frame, per vertex next to
// nothing). Faces are culled from behind, so the vertex normal is the one seen.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;
layout(location = 2) out vec3 spark_light_sum;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    world_position = world.xyz;
    world_normal = transpose(inverse(mat3(draw.model))) * in_normal;
    spark_light_sum = spark_light(world.xyz, normalize(world_normal));
    gl_Position = frame.view_proj * world;
}
