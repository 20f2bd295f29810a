#version 460
// Lays the clouds over the frame with the bolts' glow between them by depth: the
// march's light (premultiplied) plus the glow dimmed by the clouds in front of it,
// blended as premultiplied alpha (the frame shows through by the clouds'
// transmittance).
#extension GL_GOOGLE_include_directive : require
#include "interface/volume_composite.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = IMAGE_BINDING) uniform sampler2D march;
layout(set = 0, binding = FRONT_BINDING) uniform sampler2D front;
layout(set = 0, binding = GLOW_BINDING) uniform sampler2D glow;

void main() {
    vec4 clouds = texture(march, uv);
    out_color = vec4(clouds.rgb + texture(front, uv).r * texture(glow, uv).rgb, clouds.a);
}
