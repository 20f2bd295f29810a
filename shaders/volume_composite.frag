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

vec3 to_srgb(vec3 c) {
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

vec3 to_linear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    vec4 m = texture(march, uv);
    if (m.a <= 1e-4) {
        out_color = m;
        return;
    }
    uvec2 p = uvec2(gl_FragCoord.xy);
    uint h = hash(p.x * 1973u ^ p.y * 9277u ^ 0x5bd1e995u);
    float noise = unit_float(h) + unit_float(hash(h)) - 1.0;
    vec3 colour = clamp(m.rgb / m.a, 0.0, 1.0);
    vec3 dithered = to_linear(clamp(to_srgb(colour) + noise / 255.0, 0.0, 1.0));
    out_color = vec4(m.rgb + (dithered - colour) * m.a, m.a);
}
