// The paper's channel and glow of a spark, live: one ray per pixel through the raster
// frame's camera, summed over the segments binned into the workgroup's 16 x 16 tile,
// each in its bolt's colours,
// stopped at the raster depth (a segment behind a surface adds nothing), written as
// linear colour into a storage image that a full-screen pass adds to the frame, with
// the distance along the ray of what it shows in alpha (the mean of the segments'
// closest approaches, weighted by what each adds: storm's render mode lays the glow
// behind the clouds in front of it by that depth). Only
// the tiles of the bolt's span are dispatched, and those no segment reaches store black.
// Included by spark_glow.comp and, with MULTISAMPLED defined, spark_glow_ms.comp.
#extension GL_GOOGLE_include_directive : require
#include "bolt.glsl"
// `GlowUniforms`, TILE and the binding numbers (shaders/interface.rs).
#include "interface/spark_glow.glsl"

layout(local_size_x = TILE, local_size_y = TILE) in;

// g.size: the width, height, tiles across and the segment count.
layout(set = 0, binding = UNIFORMS_BINDING) uniform Glow { GlowUniforms g; };
layout(set = 0, binding = SEGMENTS_BINDING) readonly buffer Segments { Segment segments[]; };
layout(set = 0, binding = OFFSETS_BINDING) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = INDICES_BINDING) readonly buffer Indices { uint indices[]; };
#ifdef MULTISAMPLED
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2DMS depth_image;
#else
layout(set = 0, binding = DEPTH_BINDING) uniform sampler2D depth_image;
#endif
layout(set = 0, binding = GLOW_BINDING, rgba16f) uniform writeonly image2D glow_image;
// The tiles of the bolt's span: one workgroup each (those no segment reaches store
// black, so the image needs no clearing).
layout(set = 0, binding = ACTIVE_BINDING) readonly buffer Active { uint active_tiles[]; };
layout(set = 0, binding = PALETTE_BINDING) readonly buffer Palette { BoltColors palette[]; };
layout(set = 0, binding = BOLT_OF_BINDING) readonly buffer BoltOf { uint bolt_of[]; };

const uint STAGED = TILE * TILE;
shared Segment staged[STAGED];
shared uint staged_bolt[STAGED];

vec3 world(vec2 ndc, float depth) {
    vec4 p = g.inverse_view_proj * vec4(ndc, depth, 1.0);
    return p.xyz / p.w;
}

void main() {
    uint tile = active_tiles[gl_WorkGroupID.x];
    uvec2 pixel = uvec2(tile % g.size.z, tile / g.size.z) * TILE + gl_LocalInvocationID.xy;
    bool inside = pixel.x < g.size.x && pixel.y < g.size.y;
    uint begin = offsets[tile];
    uint end = offsets[tile + 1u];
    if (begin == end) {
        // A tile of the span that no segment reaches (the whole workgroup agrees).
        if (inside) {
            imageStore(glow_image, ivec2(pixel), vec4(0.0));
        }
        return;
    }
    vec2 ndc = (vec2(pixel) + 0.5) / vec2(g.size.xy) * 2.0 - 1.0;
    vec3 o = g.eye.xyz;
    vec3 d = normalize(world(ndc, 1.0) - o);
    float limit = 1.0 / 0.0;
    if (inside) {
        // Sample 0 of a multisampled depth, or the texel.
        float depth = texelFetch(depth_image, ivec2(pixel * g.scale.x), 0).r;
        if (depth < 1.0) {
            limit = length(world(ndc, depth) - o);
        }
    }
    vec3 colour = vec3(0.0);
    float weight = 0.0, weighted_depth = 0.0;
    for (uint base = begin; base < end; base += STAGED) {
        uint k = base + gl_LocalInvocationIndex;
        if (k < end) {
            uint s = indices[k];
            staged[gl_LocalInvocationIndex] = segments[s];
            staged_bolt[gl_LocalInvocationIndex] = bolt_of[s];
        }
        barrier();
        uint n = min(STAGED, end - base);
        if (inside) {
            for (uint m = 0u; m < n; m++) {
                vec3 cg = channel_glow_depth(staged[m], o, d, limit);
                BoltColors c = palette[staged_bolt[m]];
                colour += c.channel.rgb * cg.x + c.glow.rgb * cg.y;
                weight += cg.x + cg.y;
                weighted_depth += (cg.x + cg.y) * cg.z;
            }
        }
        barrier();
    }
    if (inside) {
        imageStore(glow_image, ivec2(pixel), vec4(colour, weight > 0.0 ? weighted_depth / weight : 0.0));
    }
}
