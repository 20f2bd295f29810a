#version 460
// Adds the compute glow (linear colour) to the frame; the pipeline blends additively.
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = 0) uniform sampler2D glow;

void main() {
    out_color = vec4(texture(glow, uv).rgb, 0.0);
}
