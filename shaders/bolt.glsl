// The lightning paper's per-segment terms, shared by raytrace.comp and spark_glow.comp
// (crates/raytrace/src/formulas.rs has the same on the CPU).

// GLOW_PEAK, MIN_GLOW_WIDTH and `Segment` (a.w: the radius w; b.w: the reach).
#include "interface/common.glsl"

// Distance between the ray o + t d (t >= 0) and the segment a..b; .y is t. Written
// with selects (`mix` on a bool picks, it does not blend) rather than branches: on a
// CPU device such as lavapipe both sides of every branch run anyway, with a mask kept
// for each (the branches cost more than the arithmetic).
vec2 ray_segment(vec3 o, vec3 d, vec3 a, vec3 b) {
    vec3 e = b - a;
    vec3 w0 = o - a;
    float de = dot(d, e);
    float ee = dot(e, e);
    float dw = dot(d, w0);
    float ew = dot(e, w0);
    // The closest points of the two lines, then clamped to the segment's ends; a
    // segment of no length is its point a.
    float den = ee - de * de;
    float t_line = mix(0.0, max((de * ew - ee * dw) / den, 0.0), den > 1e-12 * ee);
    float s_line = (t_line * de + ew) / ee;
    bool at_a = ee <= 1e-20 || s_line < 0.0;
    bool at_b = !at_a && s_line > 1.0;
    float s = mix(mix(s_line, 1.0, at_b), 0.0, at_a);
    float t = mix(mix(t_line, max(de - dw, 0.0), at_b), max(-dw, 0.0), at_a);
    return vec2(length((o + d * t) - (a + e * s)), t);
}

// Channel exp(-(d/w)^6) and glow 0.08 exp(-(d/W)^2), W = max(3w, 0.08), of segment s
// for the ray o + t d, or zero when it is past its reach or beyond t = limit; .z is
// the distance along the ray of the segment's closest approach.
vec3 channel_glow_depth(Segment s, vec3 o, vec3 d, float limit) {
    vec2 dt = ray_segment(o, d, s.a.xyz, s.b.xyz);
    float cx = dt.x / s.a.w;
    float cx2 = cx * cx;
    float gx = dt.x / max(3.0 * s.a.w, MIN_GLOW_WIDTH);
    vec2 terms = vec2(exp(-(cx2 * cx2 * cx2)), GLOW_PEAK * exp(-(gx * gx)));
    return vec3(mix(terms, vec2(0.0), bvec2(dt.x > s.b.w || dt.y > limit)), dt.y);
}

// `channel_glow_depth` without the depth.
vec2 channel_glow(Segment s, vec3 o, vec3 d, float limit) {
    return channel_glow_depth(s, o, d, limit).xy;
}
