// The clouds' ray march (the CPU reference's medium, `clouds::volume`, on baked
// textures): one ray a pixel through the baked box, stopped at the raster depth, with
// a start jittered within a step; Beer-Lambert extinction, two Henyey-Greenstein
// lobes, the sun's light through the baked depth towards it with Wrenninge's
// octaves, the sky, and point lights (a bolt's sampled points) through the cloud's
// own transmittance; each step integrated as Hillaire does. Writes the light over
// a = 1 - transmittance, and a, for an alpha-blended composite. Included by
// volume_march.comp and, with MULTISAMPLED defined, volume_march_ms.comp.
#extension GL_GOOGLE_include_directive : require
#include "interface/common.glsl"
#include "interface/volume.glsl"
#include "hash.glsl"

layout(local_size_x = VOLUME_TILE, local_size_y = VOLUME_TILE) in;

layout(set = 0, binding = UNIFORMS_BINDING) uniform Volume { VolumeUniforms u; };
layout(set = 0, binding = DENSITY_BINDING) uniform sampler3D density_volume;
layout(set = 0, binding = SUN_DEPTH_BINDING) uniform sampler3D sun_volume;
#ifdef MULTISAMPLED
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2DMS depth_image;
#else
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2D depth_image;
#endif
layout(set = 0, binding = IMAGE_BINDING, rgba16f) uniform writeonly image2D out_image;

const float PI = 3.14159265;

vec3 world(vec2 ndc, float depth) {
    vec4 p = u.inverse_view_proj * vec4(ndc, depth, 1.0);
    return p.xyz / p.w;
}

vec3 box_uv(vec3 p) {
    return (p - u.lo.xyz) / (u.hi.xyz - u.lo.xyz);
}

float density_at(vec3 p) {
    return texture(density_volume, box_uv(p)).r;
}

float hg(float g, float c) {
    float g2 = g * g;
    return (1.0 - g2) / (4.0 * PI * pow(max(1.0 + g2 - 2.0 * g * c, 1e-6), 1.5));
}

// Where the ray meets the box, or (1, 0) when it does not.
vec2 ray_box(vec3 o, vec3 d) {
    vec3 inv = 1.0 / d;
    vec3 a = (u.lo.xyz - o) * inv;
    vec3 b = (u.hi.xyz - o) * inv;
    float near = max(max(max(min(a.x, b.x), min(a.y, b.y)), min(a.z, b.z)), 0.0);
    float far = min(min(max(a.x, b.x), max(a.y, b.y)), max(a.z, b.z));
    return near < far ? vec2(near, far) : vec2(1.0, 0.0);
}

vec3 in_scattered(vec3 p, vec3 view) {
    float extinction = u.medium.x + u.medium.y;
    float c = dot(u.sun_direction.xyz, view);
    float depth = texture(sun_volume, box_uv(p)).r;
    vec3 light = vec3(0.0);
    float a = 1.0, b = 1.0, e = 1.0;
    for (uint i = 0u; i < uint(u.sun_direction.w); i++) {
        float phase = u.octaves.x * hg(e * u.medium.z, c) + (1.0 - u.octaves.x) * hg(e * u.medium.w, c);
        light += u.sun.rgb * (b * phase * exp(-extinction * a * depth));
        a *= u.octaves.y;
        b *= u.octaves.z;
        e *= u.octaves.w;
    }
    float isotropic = 1.0 / (4.0 * PI);
    light += u.sky.rgb * (isotropic * exp(-extinction * 0.25 * depth));
    uint steps = max(u.counts.x, 1u);
    for (uint k = 0u; k < u.size.w; k++) {
        vec3 to = u.lights[k].position.xyz;
        float d2 = dot(p - to, p - to) + u.sun.w * u.sun.w;
        float dt = length(to - p) / float(steps);
        float optical = 0.0;
        for (uint s = 0u; s < steps; s++) {
            optical += density_at(mix(p, to, (float(s) + 0.5) / float(steps)));
        }
        light += u.lights[k].color.rgb * (isotropic * exp(-extinction * optical * dt) / d2);
    }
    return light;
}

void main() {
    uvec2 pixel = gl_GlobalInvocationID.xy;
    if (pixel.x >= u.size.x || pixel.y >= u.size.y) {
        return;
    }
    vec2 ndc = (vec2(pixel) + 0.5) / vec2(u.size.xy) * 2.0 - 1.0;
    vec3 o = u.eye.xyz;
    vec3 d = normalize(world(ndc, 1.0) - o);
    float limit = 1.0 / 0.0;
    // Sample 0 of a multisampled depth, or the texel.
    float raster = texelFetch(depth_image, ivec2(pixel), 0).r;
    if (raster < 1.0) {
        limit = length(world(ndc, raster) - o);
    }
    vec2 span = ray_box(o, d);
    span.y = min(span.y, limit);
    vec3 light = vec3(0.0);
    float transmittance = 1.0;
    if (span.x < span.y) {
        uint steps = max(u.size.z, 1u);
        float dt = (span.y - span.x) / float(steps);
        float jitter = unit_float(hash(pixel.x + u.size.x * pixel.y + u.counts.y));
        float extinction = u.medium.x + u.medium.y;
        for (uint k = 0u; k < steps; k++) {
            vec3 p = o + d * (span.x + (float(k) + jitter) * dt);
            float density = density_at(p);
            if (density <= 0.0) {
                continue;
            }
            float sigma = extinction * density;
            vec3 source = in_scattered(p, d) * (u.medium.x * density);
            float step_t = exp(-sigma * dt);
            light += transmittance * (source - source * step_t) / sigma;
            transmittance *= step_t;
            if (transmittance < 1e-4) {
                break;
            }
        }
    }
    float alpha = 1.0 - transmittance;
    // Tone mapped by exposure (the frame's own colours are in [0, 1] already).
    vec3 colour = alpha > 1e-5 ? 1.0 - exp(-light / alpha * u.sky.w) : vec3(0.0);
    imageStore(out_image, ivec2(pixel), vec4(colour, alpha));
}
