#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_normal;

layout(location = 0) out vec3 world_position;
layout(location = 1) out vec3 world_normal;

void main() {
    vec4 world = draw.model * vec4(in_position, 1.0);
    world_position = world.xyz;
    world_normal = transpose(inverse(mat3(draw.model))) * in_normal;
    gl_Position = frame.view_proj * world;
}
