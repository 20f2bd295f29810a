#version 460
// Lays the clouds, with the bolts' glow between them by depth, over the frame as
// premultiplied alpha: the frame shows through by the clouds' transmittance. The
// march left linear light (`IMAGE` of interface/volume: the sun's, sky's and
// ground's, and the bolts' at unit power with the transmittance to the glow). Here
// the bolts' light and glow are scaled by the flash's moment and the light tone
// mapped by the exposure, so a flashing still view is marched once and composited
// every frame. The clouds' colour is dithered by a triangular noise of one step of
// the 8-bit sRGB output, seeded by the pixel (the same image every run), so that
// their smooth gradients show no bands.
#extension GL_GOOGLE_include_directive : require
#include "interface/volume_composite.glsl"
#include "hash.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = LIGHT_BINDING) uniform usampler2D light_image;
layout(set = 0, binding = GLOW_BINDING) uniform sampler2D glow_image;
layout(push_constant) uniform Push { CompositePush p; };

// The glow, kept at the frame's resolution or below it (while the view moves):
// fetched, or filtered.
vec3 glow_at(ivec2 pixel) {
    if (textureSize(glow_image, 0) == textureSize(light_image, 0)) {
        return texelFetch(glow_image, pixel, 0).rgb;
    }
    return texture(glow_image, uv).rgb;
}

void main() {
    ivec2 pixel = ivec2(gl_FragCoord.xy);
    uvec4 packed = texelFetch(light_image, pixel, 0);
    vec2 ba = unpackHalf2x16(packed.y);
    vec2 front = unpackHalf2x16(packed.w);
    // Where the march saw no glow, none is fetched.
    vec3 glow = front.y < 0.0 ? vec3(0.0) : glow_at(pixel) * (front.y * p.scale.z);
    float alpha = ba.y;
    if (alpha <= 1e-4) {
        out_color = vec4(glow, alpha);
        return;
    }
    vec3 sun = vec3(unpackHalf2x16(packed.x), ba.x);
    vec3 bolts = vec3(unpackHalf2x16(packed.z), front.x);
    // Tone mapped by exposure (the frame's own colours are in [0, 1] already).
    vec3 colour = 1.0 - exp(-(sun + bolts * p.scale.y) * (p.scale.x / alpha));
    uint h = hash(uint(pixel.x) * 1973u ^ uint(pixel.y) * 9277u ^ 0x5bd1e995u);
    float noise = unit_float(h) + unit_float(hash(h)) - 1.0;
    // A step of the sRGB encoding s is about 2 s of linear light per unit of s
    // (sRGB taken as gamma 2, s = sqrt(linear)): cheaper than the exact curve's two
    // powers a channel, which cost the full-screen pass 5 ms at 800x600 on lavapipe.
    vec3 step = 2.0 * sqrt(colour) / 255.0;
    out_color = vec4((colour + noise * step) * alpha + glow, alpha);
}
