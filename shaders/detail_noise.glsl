// The clouds' seeded Perlin-Worley detail noise (`clouds::noise::DetailNoise`), bit
// for bit the same hashes: SplitMix64's finaliser on 64-bit words held as uvec2 (x
// the low word, y the high), so that no device needs 64-bit integers. The constants
// are `clouds::noise`'s; a test compares this noise, through the field bake, with the
// CPU's.
#ifndef DETAIL_NOISE_GLSL
#define DETAIL_NOISE_GLSL

const int NOISE_PERIOD = 32;
const uint NOISE_OCTAVES = 3u;
const uint NOISE_GRADIENTS = 0x47524144u;
const uint NOISE_FEATURES = 0x46454154u;

// The low 64 bits of a x b.
uvec2 mul64(uvec2 a, uvec2 b) {
    uint hi, lo;
    umulExtended(a.x, b.x, hi, lo);
    return uvec2(lo, hi + a.x * b.y + a.y * b.x);
}

// z ^ (z >> s), for 0 < s < 32.
uvec2 xor_shift(uvec2 z, uint s) {
    return z ^ uvec2((z.x >> s) | (z.y << (32u - s)), z.y >> s);
}

// The hash of lattice point c (wrapped to the octave's period), the octave, a salt
// and the seed.
uvec2 noise_hash(ivec3 c, uint octave, uint salt, uvec2 seed) {
    uvec3 w = uvec3(c) & uvec3((uint(NOISE_PERIOD) << octave) - 1u);
    uvec2 z = seed
        ^ mul64(uvec2(w.x, 0u), uvec2(0x7F4A7C15u, 0x9E3779B9u))
        ^ mul64(uvec2(w.y, 0u), uvec2(0x27D4EB4Fu, 0xC2B2AE3Du))
        ^ mul64(uvec2(w.z, 0u), uvec2(0x9E3779F9u, 0x165667B1u))
        ^ mul64(uvec2(octave, 0u), uvec2(0x165667C5u, 0x27D4EB2Fu))
        ^ mul64(uvec2(salt, 0u), uvec2(0xC2B2AE63u, 0x85EBCA77u));
    z = mul64(xor_shift(z, 30u), uvec2(0x1CE4E5B9u, 0xBF58476Du));
    z = mul64(xor_shift(z, 27u), uvec2(0x133111EBu, 0x94D049BBu));
    return xor_shift(z, 31u);
}

// Three numbers in [0, 1) from a hash: its bits 0, 21 and 42 on, 21 each.
vec3 noise_unit3(uvec2 h) {
    const uint mask = 0x1FFFFFu;
    uvec3 parts = uvec3(h.x, (h.x >> 21u) | (h.y << 11u), h.y >> 10u) & mask;
    return vec3(parts) / 2097152.0;
}

float noise_remap(float value, float lo, float hi, float new_lo, float new_hi) {
    return new_lo + (value - lo) / max(hi - lo, 1e-6) * (new_hi - new_lo);
}

float noise_perlin(vec3 p, uint octave, uvec2 seed) {
    vec3 cell = floor(p);
    vec3 f = p - cell;
    ivec3 c = ivec3(cell);
    vec3 w = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    float corners[8];
    for (int k = 0; k < 8; k++) {
        ivec3 o = ivec3(k & 1, (k >> 1) & 1, k >> 2);
        vec3 g = noise_unit3(noise_hash(c + o, octave, NOISE_GRADIENTS, seed)) * 2.0 - 1.0;
        corners[k] = dot(g, f - vec3(o));
    }
    float x00 = mix(corners[0], corners[1], w.x);
    float x10 = mix(corners[2], corners[3], w.x);
    float x01 = mix(corners[4], corners[5], w.x);
    float x11 = mix(corners[6], corners[7], w.x);
    return mix(mix(x00, x10, w.y), mix(x01, x11, w.y), w.z) * 1.6;
}

float noise_worley(vec3 p, uint octave, uvec2 seed) {
    vec3 cell = floor(p);
    ivec3 c = ivec3(cell);
    float nearest = 3.4e38;
    for (int dz = -1; dz <= 1; dz++) {
        for (int dy = -1; dy <= 1; dy++) {
            for (int dx = -1; dx <= 1; dx++) {
                ivec3 o = ivec3(dx, dy, dz);
                vec3 jitter = noise_unit3(noise_hash(c + o, octave, NOISE_FEATURES, seed));
                vec3 d = cell + vec3(o) + jitter - p;
                nearest = min(nearest, dot(d, d));
            }
        }
    }
    return min(sqrt(nearest), 1.0);
}

// The noise at p (in cells of its lowest octave), in [0, 1].
float detail_noise(vec3 p, uvec2 seed) {
    float sum = 0.0, weight = 1.0, total = 0.0;
    for (uint octave = 0u; octave < NOISE_OCTAVES; octave++) {
        vec3 q = p * float(1u << octave);
        float perlin = clamp(noise_perlin(q, octave, seed) * 0.5 + 0.5, 0.0, 1.0);
        float worley = 1.0 - noise_worley(q, octave, seed);
        sum += weight * clamp(noise_remap(perlin, worley - 1.0, 1.0, 0.0, 1.0), 0.0, 1.0);
        total += weight;
        weight *= 0.5;
    }
    return sum / total;
}

#endif
