// The lightning paper's per-segment terms, shared by raytrace.comp and spark_glow.comp
// (crates/raytrace/src/formulas.rs has the same on the CPU).

const float GLOW_PEAK = 0.08;
const float MIN_GLOW_WIDTH = 0.08;

struct Segment {
    vec4 a; // w: radius w
    vec4 b; // w: reach, beyond which the segment adds nothing
};

// Distance between the ray o + t d (t >= 0) and the segment a..b; .y is t.
vec2 ray_segment(vec3 o, vec3 d, vec3 a, vec3 b) {
    vec3 e = b - a;
    vec3 w0 = o - a;
    float de = dot(d, e);
    float ee = dot(e, e);
    float dw = dot(d, w0);
    float ew = dot(e, w0);
    float s;
    float t;
    if (ee <= 1e-20) {
        s = 0.0;
        t = max(-dw, 0.0);
    } else {
        float den = ee - de * de;
        t = den > 1e-12 * ee ? max((de * ew - ee * dw) / den, 0.0) : 0.0;
        s = (t * de + ew) / ee;
        if (s < 0.0) {
            s = 0.0;
            t = max(-dw, 0.0);
        } else if (s > 1.0) {
            s = 1.0;
            t = max(de - dw, 0.0);
        }
    }
    return vec2(length((o + d * t) - (a + e * s)), t);
}

// Channel exp(-(d/w)^6) and glow 0.08 exp(-(d/W)^2), W = max(3w, 0.08), of segment s
// for the ray o + t d, or zero when it is past its reach or beyond t = limit.
vec2 channel_glow(Segment s, vec3 o, vec3 d, float limit) {
    vec2 dt = ray_segment(o, d, s.a.xyz, s.b.xyz);
    if (dt.x > s.b.w || dt.y > limit) {
        return vec2(0.0);
    }
    float cx = dt.x / s.a.w;
    float cx2 = cx * cx;
    float gx = dt.x / max(3.0 * s.a.w, MIN_GLOW_WIDTH);
    return vec2(exp(-(cx2 * cx2 * cx2)), GLOW_PEAK * exp(-(gx * gx)));
}
