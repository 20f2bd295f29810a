// The clouds' ray march (the CPU reference's medium, `clouds::volume`, on baked
// textures): one ray a pixel through the baked box, stopped at the raster depth and
// at the ground, with a start jittered within a step; Beer-Lambert extinction, two
// Henyey-Greenstein lobes (their octaves' values are the same all along a ray, so
// they are worked out once a ray), the sun's light through the baked depth towards
// it with Wrenninge's octaves, the sky, and the bolts' light baked through the cloud's
// own transmittance; each step integrated as Hillaire does. A ray that meets the
// ground brings back its light (the sun through the clouds' shadow, the sky, the
// bolts) and nothing of the frame behind. Each sample erodes the baked coarse shape
// with two tiling noise textures (`eroded`), so its detail is finer than the voxels.
//
// Writes linear light, premultiplied, as eight half floats a pixel (`IMAGE`): the
// sun's, the sky's and the ground's with a = 1 - transmittance, and the bolts' at
// unit power with the transmittance from the eye to the glow's depth (the glow
// pass's image, drawn before the march, gives the depth). The composite scales the
// bolts' light and glow by the flash and tone maps: a flash needs no new march.
//
// Empty space is stepped over: at a sample of no density, if its brick of BRICK^3
// voxels holds none within a voxel of it (`clouds::volume::Baked::occupancy`), the
// march goes on at the first of its steps past the brick. The samples it takes are
// the ones it would have taken without skipping.
//
// Each invocation takes a block of `pattern.x` pixels a side and marches the one at
// offset `pattern.yz`: a full image is one dispatch of 1-pixel blocks; a moving view
// marches one pixel of each 4 x 4 block at half the steps and writes it over the
// block (`pattern.w`), and a still one marches the sixteen offsets at full quality
// over sixteen frames.
// Included by volume_march.comp and, with MULTISAMPLED defined, volume_march_ms.comp.
#extension GL_GOOGLE_include_directive : require
#include "interface/common.glsl"
#include "interface/volume.glsl"
#include "hash.glsl"

layout(local_size_x = VOLUME_TILE, local_size_y = VOLUME_TILE) in;

layout(set = 0, binding = UNIFORMS_BINDING) readonly buffer Volume { VolumeUniforms u; };
layout(set = 0, binding = MEDIUM_BINDING) uniform sampler3D medium_volume;
layout(set = 0, binding = BOLT_LIGHT_BINDING) uniform sampler3D bolt_volume;
layout(set = 0, binding = GROUND_BINDING) uniform sampler2D ground_map;
#ifdef MULTISAMPLED
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2DMS depth_image;
#else
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2D depth_image;
#endif
layout(set = 0, binding = GLOW_BINDING) uniform sampler2D glow_image;
layout(set = 0, binding = BRICKS_BINDING) uniform sampler3D bricks;
layout(set = 0, binding = BASE_NOISE_BINDING) uniform sampler3D base_noise;
layout(set = 0, binding = DETAIL_NOISE_BINDING) uniform sampler3D detail_noise;
layout(set = 0, binding = IMAGE_BINDING, rgba32ui) uniform writeonly uimage2D out_image;

const float PI = 3.14159265;
const float ISOTROPIC = 1.0 / (4.0 * PI);

vec3 world(vec2 ndc, float depth) {
    vec4 p = u.inverse_view_proj * vec4(ndc, depth, 1.0);
    return p.xyz / p.w;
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

// `value` moved from [lo, 1] to [0, 1] (Nubis's remap), within [0, 1].
float erode_by(float value, float lo) {
    return clamp((value - lo) / max(1.0 - lo, 1e-6), 0.0, 1.0);
}

// The coarse density `coarse` at `p` eroded (`clouds::volume::erosion::Erosion::erode`):
// the base noise, the detail (wisps near the base, billows above, its coordinates
// pushed by the base noise) and the flat base. A preview leaves out the detail (the
// CPU reference has no preview).
float eroded(float coarse, vec3 p) {
    float strength = u.erosion.x;
    float height = p.y - u.erosion.z;
    float shape = coarse * clamp(height / BASE_FADE, 0.0, 1.0);
    // A saturated core stays 1 through both remaps: no noise to fetch.
    if (shape >= 1.0) {
        return 1.0;
    }
    float n = texture(base_noise, p * u.erosion.y).r;
    float d = erode_by(shape, strength * n);
    // A preview (moving, at half the steps) leaves out the detail.
    if (d <= 0.0 || u.pattern.w == 1u) {
        return d;
    }
    vec3 q = p * (u.erosion.y / DETAIL_SHARE) + vec3((n - 0.5) * DISTORTION * 2.0);
    float cellular = texture(detail_noise, q).r;
    float billows = clamp(height / BILLOW_HEIGHT, 0.0, 1.0);
    float detail = cellular + (1.0 - 2.0 * cellular) * (1.0 - billows);
    return erode_by(d, strength * DETAIL * detail);
}

// The sun's light through each octave (the phase worked out once a ray) and the
// sky's, at an optical depth `depth` towards the sun (`clouds::volume::sun_and_sky`).
vec3 sun_and_sky(float depth, float phases[MAX_OCTAVES], uint octaves) {
    float extinction = u.medium.y;
    vec3 light = vec3(0.0);
    float a = 1.0;
    for (uint i = 0u; i < octaves; i++) {
        light += u.sun.rgb * (phases[i] * exp(-extinction * a * depth));
        a *= u.octaves.y;
    }
    return light + u.sky.rgb * (ISOTROPIC * exp(-extinction * 0.25 * depth));
}

// The ground's light at `q` (`clouds::volume::ground_radiance`): the sun's through
// the clouds from the baked depth to the sun where the sun's ray from `q` enters the
// box (nothing is in the way below it) and the sky's, and in `bolt_light` the bolts'
// at unit power, from the ground map.
vec3 ground_light(vec3 q, out vec3 bolt_light) {
    vec2 uv = (q.xz - u.ground_box.xy) / (u.ground_box.zw - u.ground_box.xy);
    vec3 bolts = texture(ground_map, uv).rgb;
    // Past the map, its edge fades as a light above the map's centre does far from it
    // (as the cube of the distance): the clamped edge was drawn out to the horizon
    // as wedges.
    vec2 inside = clamp(uv, 0.0, 1.0);
    if (uv != inside) {
        vec2 centre = 0.5 * (u.ground_box.xy + u.ground_box.zw);
        vec2 edge = mix(u.ground_box.xy, u.ground_box.zw, inside);
        float fade = length(edge - centre) / max(length(q.xz - centre), 1e-6);
        bolts *= fade * fade * fade;
    }
    float sun = 1.0;
    vec2 span = ray_box(q, u.sun_direction.xyz);
    if (span.x < span.y) {
        vec3 entry = q + u.sun_direction.xyz * span.x;
        float depth = texture(medium_volume, (entry - u.lo.xyz) / (u.hi.xyz - u.lo.xyz)).g;
        sun = exp(-u.medium.y * depth);
    }
    float cos_sun = max(u.sun_direction.y, 0.0);
    bolt_light = u.ground_albedo.rgb * bolts * (u.sun.w / PI);
    return u.ground_albedo.rgb * (u.sun.rgb * (sun * cos_sun) / PI + u.sky.rgb * u.ground.z);
}

// What a ray brings back, packed (`IMAGE`): the sun's, sky's and ground's light
// (premultiplied) and alpha, and the bolts' light at unit power and the
// transmittance to the glow's depth (-1: no glow at the pixel).
uvec4 march(uvec2 pixel) {
    vec2 ndc = (vec2(pixel) + 0.5) / vec2(u.size.xy) * 2.0 - 1.0;
    vec3 o = u.eye.xyz;
    vec3 d = normalize(world(ndc, 1.0) - o);
    float limit = 1.0 / 0.0;
    // Sample 0 of a multisampled depth, or the texel.
    float raster = texelFetch(depth_image, ivec2(pixel), 0).r;
    if (raster < 1.0) {
        limit = length(world(ndc, raster) - o);
    }
    float ground = 1.0 / 0.0;
    if (u.ground.y > 0.0 && o.y > u.ground.x && d.y < 0.0) {
        ground = (u.ground.x - o.y) / d.y;
    }
    // The glow may be kept at a lower resolution than the frame: its depth (alpha)
    // is taken from the one texel holding the pixel, since depths blended across the
    // bolt's edge are no surface's.
    vec2 glow_uv = (vec2(pixel) + 0.5) / vec2(u.size.xy);
    ivec2 glow_texel = ivec2(glow_uv * vec2(textureSize(glow_image, 0)));
    float glow_depth = texelFetch(glow_image, glow_texel, 0).a;
    vec2 span = ray_box(o, d);
    span.y = min(span.y, min(limit, ground));
    vec3 light = vec3(0.0);
    vec3 bolt_light = vec3(0.0);
    float transmittance = 1.0;
    float front = -1.0;
    if (span.x < span.y) {
        uint octaves = clamp(uint(u.sun_direction.w), 1u, MAX_OCTAVES);
        float phases[MAX_OCTAVES];
        float c = dot(u.sun_direction.xyz, d), b = 1.0, e = 1.0;
        for (uint i = 0u; i < octaves; i++) {
            phases[i] = b * (u.octaves.x * hg(e * u.medium.z, c) + (1.0 - u.octaves.x) * hg(e * u.medium.w, c));
            b *= u.octaves.z;
            e *= u.octaves.w;
        }
        // A preview takes half the steps.
        uint steps = max(u.pattern.w == 1u ? u.size.z / 2u : u.size.z, 1u);
        float dt = (span.y - span.x) / float(steps);
        vec3 voxels = vec3(textureSize(medium_volume, 0));
        vec3 brick_size = (u.hi.xyz - u.lo.xyz) / voxels * float(BRICK);
        float jitter = unit_float(hash(pixel.x + u.size.x * pixel.y + u.size.w));
        vec3 inverse_span = 1.0 / (u.hi.xyz - u.lo.xyz);
        bool bolts = u.sun.w > 0.0;
        float strength = u.erosion.x;
        for (uint k = 0u; k < steps; k++) {
            float t = span.x + (float(k) + jitter) * dt;
            if (front < 0.0 && t > glow_depth) {
                front = transmittance;
            }
            vec3 p = o + d * t;
            // Each sample of the coarse shape is moved by up to a quarter of a voxel
            // along each axis, seeded by the pixel and the step: the trilinear
            // interpolation's creases at the voxels' planes, which showed as contour
            // rings on curved clouds, become a fine grain (half a voxel, before the
            // erosion's detail hid most of them, left a grain of its own on the
            // denser clouds).
            uint h = hash(pixel.x * 73856093u ^ pixel.y * 19349663u ^ k * 83492791u ^ u.size.w);
            vec3 wobble = vec3(unit_float(h), unit_float(hash(h)), unit_float(hash(h + 1u))) - 0.5;
            vec3 uvw = (p - u.lo.xyz) * inverse_span + wobble / (2.0 * voxels);
            vec2 m = texture(medium_volume, uvw).rg;
            if (m.r <= 0.0) {
                ivec3 brick = ivec3(clamp(uvw, 0.0, 1.0) * voxels) / int(BRICK);
                if (texelFetch(bricks, brick, 0).r <= 0.0) {
                    // The ray's exit from the brick, and the first step past it.
                    vec3 lo = u.lo.xyz + vec3(brick) * brick_size;
                    vec3 far = mix(lo, lo + brick_size, greaterThan(d, vec3(0.0)));
                    vec3 exits = (far - o) / d;
                    float exit = min(min(exits.x, exits.y), exits.z);
                    float next = ceil((exit - span.x) / dt - jitter);
                    if (next > float(k + 1u)) {
                        k = uint(min(next, float(steps))) - 1u;
                    }
                }
                continue;
            }
            float density = strength > 0.0 ? eroded(m.r, p) : m.r;
            if (density <= 0.0) {
                continue;
            }
            float sigma = u.medium.y * density;
            float step_t = exp(-sigma * dt);
            // What a unit of source light gives over the step: (1 - exp(-sigma dt)) /
            // sigma, or its limit dt in a medium of no extinction (a density scale,
            // scattering and absorption of 0).
            float gain = transmittance * u.medium.x * density * (sigma > 1e-6 ? (1.0 - step_t) / sigma : dt);
            light += gain * sun_and_sky(m.g, phases, octaves);
            if (bolts) {
                bolt_light += gain * texture(bolt_volume, uvw).rgb;
            }
            transmittance *= step_t;
            if (transmittance < 1e-4) {
                break;
            }
        }
    }
    if (front < 0.0) {
        front = transmittance;
    }
    if (ground < limit) {
        vec3 ground_bolts;
        light += transmittance * ground_light(o + d * ground, ground_bolts);
        bolt_light += transmittance * ground_bolts;
        transmittance = 0.0;
        if (glow_depth > ground) {
            front = 0.0;
        }
    }
    if (glow_depth <= 0.0) {
        front = -1.0;
    }
    return uvec4(
        packHalf2x16(light.rg),
        packHalf2x16(vec2(light.b, 1.0 - transmittance)),
        packHalf2x16(bolt_light.rg),
        packHalf2x16(vec2(bolt_light.b, front)));
}

void main() {
    uvec2 block = gl_GlobalInvocationID.xy * u.pattern.x;
    uvec2 pixel = min(block + u.pattern.yz, u.size.xy - 1u);
    if (block.x >= u.size.x || block.y >= u.size.y) {
        return;
    }
    uvec4 result = march(pixel);
    if (u.pattern.w == 0u) {
        if (pixel == block + u.pattern.yz) {
            imageStore(out_image, ivec2(pixel), result);
        }
        return;
    }
    uvec2 end = min(block + u.pattern.x, u.size.xy);
    for (uint y = block.y; y < end.y; y++) {
        for (uint x = block.x; x < end.x; x++) {
            imageStore(out_image, ivec2(x, y), result);
        }
    }
}
