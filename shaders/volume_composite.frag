#version 460
// Lays the clouds, with the bolts' glow between them by depth (the march's image), over
// the frame as premultiplied alpha: the frame shows through by the clouds'
// transmittance. The clouds' colour is dithered by a triangular noise of one step of
// the 8-bit sRGB output, seeded by the pixel (the same image every run), so that
// their smooth gradients show no bands.
#extension GL_GOOGLE_include_directive : require
#include "interface/volume_composite.glsl"
#include "hash.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = IMAGE_BINDING) uniform sampler2D march;

void main() {
    vec4 m = texture(march, uv);
    if (m.a <= 1e-4) {
        out_color = m;
        return;
    }
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint h = hash(p.x * 1973u ^ p.y * 9277u ^ 0x5bd1e995u);
    float noise = unit_float(h) + unit_float(hash(h)) - 1.0;
    // A step of the sRGB encoding s is about 2 s of linear light per unit of s
    // (sRGB taken as gamma 2, s = sqrt(linear)): cheaper than the exact curve's two
    // powers a channel, which cost the full-screen pass 5 ms at 800x600 on lavapipe.
    vec3 colour = clamp(m.rgb / m.a, 0.0, 1.0);
    vec3 step = 2.0 * sqrt(colour) / 255.0;
    out_color = vec4(m.rgb + noise * step * m.a, m.a);
}
