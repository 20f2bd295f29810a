#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"

// Unlit coloured lines (axes, sparks): the vertex colour times the draw's emission.

layout(location = 0) in vec3 in_position;
layout(location = 1) in vec3 in_color;

layout(location = 0) out vec3 color;

void main() {
    color = in_color * draw.emission.rgb;
    gl_Position = frame.view_proj * draw.model * vec4(in_position, 1.0);
}
