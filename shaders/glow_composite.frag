#version 460
// Adds the compute glow (linear colour) to the frame; the pipeline blends additively.
#extension GL_GOOGLE_include_directive : require
#include "interface/glow_composite.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = GLOW_BINDING) uniform sampler2D glow;

void main() {
    out_color = vec4(texture(glow, uv).rgb, 0.0);
}
