#version 460
// The lightning paper's renderer (crates/raytrace has the same formulas on the CPU):
// one ray per pixel; channel exp(-(d/w)^6) and glow 0.08 exp(-(d/W)^2) summed over the
// segments binned into this workgroup's 16 x 16 tile (or all of them, brute force),
// staged through shared memory; the scene lit by points sampled along the bolt, with
// shadow rays; tone mapping to packed RGBA8.
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_vote : require
#include "bolt.glsl"
#include "interface/raytrace.glsl"
#include "hash.glsl"
#include "intersect.glsl"
#include "tone.glsl"

// A workgroup per 16 x 16 tile, of 8 x 8 invocations that each shade a 2 x 2 quad of
// its pixels: every segment the tile stages in shared memory is then read once for
// four pixels (lavapipe reads shared memory one lane at a time, and those reads were
// most of the channel and glow's cost), and with SHARED_LIGHT the quad's pixels share
// their light estimates (crates/raytrace/src/quad.rs).
layout(local_size_x = TILE / 2u, local_size_y = TILE / 2u) in;

// TILE, the flags (BRUTE_FORCE, SCENE, SRGB, EXPOSURE; NO_SEGMENTS: this dispatch's
// tiles hold no segment, so the segment loop is left out, as lavapipe would run it
// once, masked, for each; SHARED_LIGHT; EMPTY: this dispatch's tiles see no primitive
// and hold no segment (crates/raytrace seen_tiles.rs), so their pixels are stored
// black without shading them), POOL, EPSILON, `Params`, `Primitive` and the binding
// numbers come from shaders/interface.rs, as src/render/bolt_trace.rs sees them.
layout(set = 0, binding = PARAMS_BINDING) uniform Given { Params given; };
// The parameters, copied once at the top of `main` (as the primitives are, below).
Params p;

// The scene's primitives, sorted by kind: this many spheres, then planes, then boxes.
// Specialization constants, so that the loops over them unroll (a pipeline per count).
layout(constant_id = 0) const uint SPHERES = 0u;
layout(constant_id = 1) const uint PLANES = 0u;
layout(constant_id = 2) const uint BOXES = 0u;
// BRUTE_FORCE | SCENE | SRGB | EXPOSURE | NO_SEGMENTS | SHARED_LIGHT | EMPTY: a
// constant too, as lavapipe runs both sides of a branch on a uniform value.
layout(constant_id = 3) const uint FLAGS = 0u;

layout(set = 0, binding = SEGMENTS_BINDING) readonly buffer Segments { Segment segments[]; };
// The segments that can reach each band of TILE x 2 pixels (a row of the workgroup's
// invocations), then those of each tile: a band's list is `indices[offsets[b] ..
// offsets[b + 1]]`, tile t's at b = the band count + t (crates/raytrace tiles.rs).
layout(set = 0, binding = OFFSETS_BINDING) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = INDICES_BINDING) readonly buffer Indices { uint indices[]; };
// POOL points drawn along the bolt in proportion to length, in k-d order
// (crates/raytrace/light.rs, kd_order.rs), in a uniform block (lavapipe reads a
// storage buffer one lane at a time, even at an index every lane shares:
// src/render/bolt_trace.rs), a word a point: x and y in 11 bits and z in 10, steps
// across the pool's box (crates/raytrace/packed_pool.rs). A
// pixel's points differ from lane to lane, so each word is a load a lane: one word
// instead of three floats cut the sample loop from 246 to 211 instructions.
layout(set = 0, binding = LIGHT_POOL_BINDING) uniform Pool { uvec4 pool[POOL / 4u]; };

vec3 pool_point(uint i) {
    uint w = pool[i >> 2u][i & 3u];
    return p.pool_origin.xyz + p.pool_step.xyz * vec3(uvec3(w & 2047u, (w >> 11u) & 2047u, w >> 22u));
}
// In a uniform block: lavapipe reads a storage buffer one lane at a time, even where
// every lane reads the same primitive (src/render/bolt_trace.rs). One more entry than
// primitives: a GLSL array cannot be empty.
const uint PRIMITIVES = SPHERES + PLANES + BOXES;
layout(set = 0, binding = PRIMITIVES_BINDING) uniform Primitives { Primitive primitives[PRIMITIVES + 1u]; };
// The tiles in dispatch order, those with segments first. A dispatch shades `count`
// of them from `first` on, in rows of gl_NumWorkGroups.x workgroups (one row up to
// 65535 tiles, the least a device allows a dimension); the spare workgroups of the
// last row store nothing.
layout(set = 0, binding = ORDER_BINDING) readonly buffer Order { uint order[]; };
layout(push_constant) uniform Dispatch { uint first; uint count; } dispatch;
layout(set = 0, binding = PIXELS_BINDING) writeonly buffer Pixels { uint pixels[]; };

// The primitives, copied once per invocation at the top of `main`: lavapipe reads a
// buffer once for all lanes only in straight-line code at a constant index, and one
// lane at a time inside any branch or loop, where the shadow tests use each primitive
// once a light sample (the copies took the paper's figure from 2181 to 1121 million
// instructions).
vec4 primitive_a[PRIMITIVES + 1u];
vec4 primitive_b[PRIMITIVES + 1u];
vec3 primitive_albedo[PRIMITIVES + 1u];

// Segments staged at a time, shared out among the workgroup's subgroups (64 each on
// lavapipe's 8 subgroups of 8 lanes, 256 on a GPU's 2 of 32): 16 KiB.
const uint STAGED = 512u;
shared Segment staged[STAGED];

// The primitives as seen from a shaded point `from`: the terms of the shadow tests that
// do not change from one light sample to the next (lavapipe does not hoist them out of
// the sample loop itself). A sphere's centre less `from` and, in w, its squared
// distance from `from` less its radius squared; a plane's normal and, in w, its signed
// distance to `from`; a box's centre less `from` and its half size. One set for each
// of the invocation's four pixels (`q`).
vec4 seen_a[4][PRIMITIVES + 1u];
vec3 seen_b[4][PRIMITIVES + 1u];

void seen_from(uint q, vec3 from) {
    for (uint k = 0u; k < PRIMITIVES; k++) {
        vec4 a = primitive_a[k];
        vec3 b = primitive_b[k].xyz;
        if (k < SPHERES) {
            vec3 centre = a.xyz - from;
            seen_a[q][k] = vec4(centre, dot(centre, centre) - a.w * a.w);
        } else if (k < SPHERES + PLANES) {
            seen_a[q][k] = vec4(a.xyz, dot(a.xyz, from) - a.w);
        } else {
            seen_a[q][k] = vec4((a.xyz + b) * 0.5 - from, 0.0);
            seen_b[q][k] = (b - a.xyz) * 0.5;
        }
    }
}

// Whether a primitive meets the shadow ray from pixel q's `from` (see `seen_from`) to
// from + delta, of squared length `length2`, without a division or a square root: the
// tests take the segment as it is, not as a direction and a distance. One loop per
// kind, each test folded into the result without branching: on a CPU device the lanes
// of a SIMD group then run one straight line of code per primitive (a branch on the
// kind, or an early return, made lavapipe run every kind's test for every primitive).
// crates/raytrace/src/shadow.rs has the same tests (`Primitive::blocks`).
bool occluded(uint q, vec3 delta, float length2) {
    const uint spheres = SPHERES;
    const uint planes = SPHERES + PLANES;
    const uint boxes = SPHERES + PLANES + BOXES;
    bool blocked = false;
    for (uint k = 0u; k < spheres; k++) {
        // The squared distance to the centre c of the point at s in [0, 1] along the
        // segment, less r^2, is f(s) = length2 s^2 - 2 t s + (|c|^2 - r^2), t = c.delta:
        // in the way when its least value on [0, 1] is negative. That is
        // |c|^2 - r^2 - t^2 / length2 where t / length2 lies inside, else f at an end.
        vec4 c = seen_a[q][k];
        float t = dot(c.xyz, delta);
        bool inner = t > 0.0 && t < length2;
        blocked = blocked || (inner ? t * t > c.w * length2 : min(c.w, length2 - 2.0 * t + c.w) < 0.0);
    }
    for (uint k = spheres; k < planes; k++) {
        // In the way only when the two ends are on its two sides.
        vec4 pl = seen_a[q][k];
        blocked = blocked || pl.w * (pl.w + dot(pl.xyz, delta)) < 0.0;
    }
    for (uint k = planes; k < boxes; k++) {
        // Separating axes: the box's three and the segment's cross products with
        // them, for the segment's midpoint m and half h, both relative to the
        // box's centre (Ericson, Real-Time Collision Detection, 5.3.3).
        vec3 h = delta * 0.5;
        vec3 m = h - seen_a[q][k].xyz;
        vec3 e = seen_b[q][k];
        vec3 ah = abs(h);
        bool apart = any(greaterThan(abs(m), e + ah));
        apart = apart || abs(m.y * h.z - m.z * h.y) > e.y * ah.z + e.z * ah.y;
        apart = apart || abs(m.z * h.x - m.x * h.z) > e.x * ah.z + e.z * ah.x;
        apart = apart || abs(m.x * h.y - m.y * h.x) > e.x * ah.y + e.y * ah.x;
        blocked = blocked || !apart;
    }
    // Two points closer than EPSILON see each other (tested last, without a branch).
    return blocked && length2 > EPSILON * EPSILON;
}

// The pool index of light sample `k` of the pixel in `slot` of a quad whose hash is
// `base`, stratified: a place in the k-th of the sample count's equal runs of the pool,
// at the fraction base + (4k + slot) x (the golden ratio's) of the run, a Weyl
// sequence (crates/raytrace light.rs computes it the same way, bit for bit). The top
// 10 bits of the sum are the place in a run, as POOL is 2^10.
uint sample_index(uint base, uint slot, uint k) {
    uint place = k * POOL + ((base + (4u * k + slot) * 2654435769u) >> 22u);
    return min(uint(float(place) * p.tone.y), POOL - 1u);
}

// The light of each of the invocation's four pixels, summed over the sample loop in
// `main`: the sum of cos / (1 + distance^2) over the pixel's light samples that nothing
// shadows. The loop takes a sample of each pixel in turn, one pass for all four: a
// loop for each pixel paid lavapipe's per-pass masking four times over, and gave the
// CPU four chains of work in a row where now they interleave (0.93x the frame).
struct Light {
    vec3 from;   // the shaded point, lifted off its surface
    vec3 normal;
    uint base;   // the hash of (seed, quad) that places the samples
    uint slot;   // the pixel's slot in its quad (0 unless SHARED_LIGHT)
    vec3 next;   // the next sample's point, read a sample ahead
    uint index;  // the pool index of the one after, worked out two ahead
    float sum;
};
Light light[4];

// Pixel q's light before its first sample. Each sample's point is read one sample
// ahead, and its pool index worked out two ahead: the pool's one-lane-at-a-time reads
// and the index's arithmetic are long chains of latency, which the shadow test of the
// sample before then hides (the reads past the last sample are never used). One hash
// a pixel, not one a sample. docs/PERFORMANCE.md has the figures of both.
void light_start(uint q, vec3 point, vec3 normal, uint quad, uint slot) {
    light[q].from = point + normal * 1e-3;
    light[q].normal = normal;
    seen_from(q, light[q].from);
    light[q].base = hash(p.counts.z ^ hash(quad));
    light[q].slot = slot;
    light[q].next = pool_point(sample_index(light[q].base, slot, 0u));
    light[q].index = sample_index(light[q].base, slot, 1u);
    light[q].sum = 0.0;
}

// Sample k of pixel q, added to its sum where the pixel is `lit` (sees a surface). The
// shadow test runs for every lane, lit or not: cheaper than a branch on a CPU device,
// and the same sum.
void light_step(uint q, uint k, bool lit) {
    vec3 point = light[q].next;
    light[q].next = pool_point(light[q].index);
    light[q].index = sample_index(light[q].base, light[q].slot, k + 2u);
    vec3 to = point - light[q].from;
    float d2 = dot(to, to);
    float c = dot(light[q].normal, to) / max(sqrt(d2), 1e-6);
    bool blocked = occluded(q, to, d2);
    light[q].sum += lit && c > 0.0 && !blocked ? c / (1.0 + d2) : 0.0;
}

// What one pixel needs through the shader: where it is, its ray, the scene's hit
// along it (limit is infinite for none: the primitive it hit, its normal and albedo)
// and the channel and glow summed so far.
struct Pixel {
    uvec2 at;
    bool inside;
    vec3 d;
    float limit;
    bool hit;
    uint primitive;
    vec3 normal;
    vec3 albedo;
    vec2 channel_glow;
};

// The pixel in `slot` (0 to 3: left to right, then top to bottom) of this
// invocation's 2 x 2 quad of `tile`.
uvec2 quad_pixel(uvec2 tile, uint slot) {
    return tile * TILE + 2u * gl_LocalInvocationID.xy + uvec2(slot & 1u, slot >> 1u);
}

// Pixel `slot` of this invocation's quad (`quad_pixel`; of a spare workgroup's: never
// inside the image).
Pixel start(uvec2 tile, uint slot, bool spare) {
    Pixel px;
    px.at = quad_pixel(tile, slot);
    uint width = p.size.x;
    uint height = p.size.y;
    px.inside = !spare && px.at.x < width && px.at.y < height;
    float aspect = p.right.w;
    float tan_half = p.forward.w;
    float x = (2.0 * (float(px.at.x) + 0.5) / float(width) - 1.0) * aspect * tan_half;
    float y = (1.0 - 2.0 * (float(px.at.y) + 0.5) / float(height)) * tan_half;
    vec3 o = p.eye.xyz;
    vec3 d = normalize(p.forward.xyz + x * p.right.xyz + y * p.up.xyz);
    px.d = d;
    px.limit = 1.0 / 0.0;
    px.hit = false;
    px.primitive = 0u;
    px.normal = vec3(0.0);
    px.albedo = vec3(0.0);
    px.channel_glow = vec2(0.0);
    if (px.inside && (FLAGS & SCENE) != 0u) {
        // One loop per kind (see `occluded`); the nearest hit wins, the first of
        // equally near ones.
        const uint spheres = SPHERES;
        const uint planes = SPHERES + PLANES;
        for (uint k = 0u; k < PRIMITIVES; k++) {
            vec4 h;
            if (k < spheres) {
                h = intersect_sphere(primitive_a[k], o, d);
            } else if (k < planes) {
                h = intersect_plane(primitive_a[k], o, d);
            } else {
                h = intersect_box(primitive_a[k].xyz, primitive_b[k].xyz, o, d);
            }
            if (h.w > 0.0 && (!px.hit || h.w < px.limit)) {
                px.hit = true;
                px.limit = h.w;
                px.primitive = k;
                px.normal = dot(h.xyz, d) > 0.0 ? -h.xyz : h.xyz;
                px.albedo = primitive_albedo[k];
            }
        }
    }
    return px;
}

// light_start for pixel `px` in `slot` of the invocation's quad: its light's quad is
// itself unless SHARED_LIGHT. A pixel that sees no surface starts at the eye (its sum
// stays 0).
void light_of(Pixel px, uint slot) {
    uint width = p.size.x;
    bool sharing = (FLAGS & SHARED_LIGHT) != 0u;
    uint quad = sharing ? (px.at.y >> 1u) * ((width + 1u) >> 1u) + (px.at.x >> 1u) : px.at.y * width + px.at.x;
    vec3 point = p.eye.xyz + px.d * (px.hit ? px.limit : 0.0);
    light_start(slot, point, px.normal, quad, sharing ? slot : 0u);
}

// Whether two pixels see the same smooth surface (crates/raytrace quad.rs).
bool same_surface(Pixel a, Pixel b) {
    return a.hit && b.hit && a.primitive == b.primitive && dot(a.normal, b.normal) > 0.9;
}

// The pixel's colour (channel, glow and the lit scene, whose light sums per sample
// are `mean`), tone-mapped and stored.
void finish(Pixel px, float mean) {
    if (!px.inside) {
        return;
    }
    vec3 colour = p.channel_color.xyz * px.channel_glow.x + p.glow_color.xyz * px.channel_glow.y;
    uint index = px.at.y * p.size.x + px.at.x;
    if (px.hit) {
        float energy = mean * p.light_color.w * p.ambient.w;
        colour += px.albedo * (p.ambient.xyz + p.light_color.xyz * energy);
    }
    if ((FLAGS & EXPOSURE) != 0u) {
        colour = filmic(colour * p.tone.x);
    }
    colour = clamp(colour, vec3(0.0), vec3(1.0));
    if ((FLAGS & SRGB) != 0u) {
        colour = vec3(srgb(colour.r), srgb(colour.g), srgb(colour.b));
    }
    uvec3 bytes = uvec3(colour * 255.0 + 0.5);
    pixels[index] = bytes.r | (bytes.g << 8u) | (bytes.b << 16u) | (255u << 24u);
}

void main() {
    p = given;
    for (uint k = 0u; k < PRIMITIVES; k++) {
        primitive_a[k] = primitives[k].a;
        primitive_b[k] = primitives[k].b;
        primitive_albedo[k] = primitives[k].albedo.xyz;
    }
    // A spare workgroup past the count works on the last tile but stores nothing: an
    // early return would put the rest of the shader inside a branch.
    uint group = gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x;
    bool spare = group >= dispatch.count;
    uint tile = order[dispatch.first + min(group, dispatch.count - 1u)];
    uvec2 at = uvec2(tile % p.size.z, tile / p.size.z);
    if ((FLAGS & EMPTY) != 0u) {
        // Black, as `finish` would store a pixel with nothing in it.
        for (uint slot = 0u; slot < 4u; slot++) {
            uvec2 pixel = quad_pixel(at, slot);
            if (!spare && pixel.x < p.size.x && pixel.y < p.size.y) {
                pixels[pixel.y * p.size.x + pixel.x] = 255u << 24u;
            }
        }
        return;
    }
    Pixel px[4] = Pixel[4](start(at, 0u, spare), start(at, 1u, spare), start(at, 2u, spare), start(at, 3u, spare));

    vec3 o = p.eye.xyz;
    bool brute = (FLAGS & BRUTE_FORCE) != 0u;
    // A subgroup that is one row of invocations (lavapipe's 8 lanes) visits only the
    // segments that reach its band, about a quarter fewer than its tile's in the
    // paper's figure; a wider one, its tile's.
    bool one_row = subgroupAllEqual(gl_LocalInvocationID.y);
    uint band = (at.y * (TILE / 2u) + gl_LocalInvocationID.y) * p.size.z + at.x;
    uint list = one_row ? band : p.counts.x + tile;
    uint begin = brute ? 0u : offsets[list];
    uint end = brute ? p.size.w : offsets[list + 1u];
    // Each subgroup stages the tile's segments for itself, into its own share of the
    // shared memory, and waits only for its own lanes: on lavapipe a workgroup
    // barrier() suspends and resumes every SIMD group, and a subgroup barrier costs
    // next to nothing (docs/PERFORMANCE.md). Every loop tests its condition after its
    // body: lavapipe runs one more, masked, pass of a loop that tests first.
    uint share = STAGED / gl_NumSubgroups;
    uint own = gl_SubgroupID * share;
    if ((FLAGS & NO_SEGMENTS) == 0u && begin < end) {
        uint base = begin;
        do {
            uint n = min(share, end - base);
            uint j = gl_SubgroupInvocationID;
            do {
                if (j < n) {
                    uint k = base + j;
                    staged[own + j] = segments[brute ? k : indices[k]];
                }
                j += gl_SubgroupSize;
            } while (j < n);
            subgroupMemoryBarrierShared();
            subgroupBarrier();
            uint m = 0u;
            do {
                Segment s = staged[own + m];
                for (uint q = 0u; q < 4u; q++) {
                    px[q].channel_glow += channel_glow(s, o, px[q].d, px[q].limit);
                }
                m++;
            } while (m < n);
            subgroupBarrier();
            base += share;
        } while (base < end);
    }
    light_of(px[0], 0u);
    light_of(px[1], 1u);
    light_of(px[2], 2u);
    light_of(px[3], 3u);
    // No light from a bolt of no length, nor for four pixels that see no surface.
    if (p.ambient.w > 0.0 && (px[0].hit || px[1].hit || px[2].hit || px[3].hit)) {
        uint k = 0u;
        do {
            light_step(0u, k, px[0].hit);
            light_step(1u, k, px[1].hit);
            light_step(2u, k, px[2].hit);
            light_step(3u, k, px[3].hit);
            k++;
        } while (k < p.counts.y);
    }
    float sums[4] = float[4](light[0].sum, light[1].sum, light[2].sum, light[3].sum);
    for (uint q = 0u; q < 4u; q++) {
        // The mean of the sums of the quad's pixels on this one's surface, in slot
        // order, as the CPU adds them; unshared, its own.
        float sum = 0.0;
        uint count = 0u;
        for (uint m = 0u; m < 4u; m++) {
            bool mate = (FLAGS & SHARED_LIGHT) != 0u ? same_surface(px[q], px[m]) : m == q;
            sum += mate ? sums[m] : 0.0;
            count += mate ? 1u : 0u;
        }
        finish(px[q], sum / float(max(count, 1u) * p.counts.y));
    }
}
