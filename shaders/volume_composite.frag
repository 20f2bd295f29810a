#version 460
// Lays the clouds, with the bolts' glow between them by depth (the march's image), over
// the frame as premultiplied alpha: the frame shows through by the clouds'
// transmittance.
#extension GL_GOOGLE_include_directive : require
#include "interface/volume_composite.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = IMAGE_BINDING) uniform sampler2D march;

void main() {
    out_color = texture(march, uv);
}
