// Ray and primitive intersections of raytrace.comp (crates/raytrace scene.rs has the
// same on the CPU). Needs EPSILON (interface/raytrace.glsl).

// Nearest t > EPSILON on a primitive, and the outward normal there; t < 0 for none.
vec4 intersect_sphere(vec4 s, vec3 o, vec3 d) {
    vec3 oc = o - s.xyz;
    float b = dot(oc, d);
    float c = dot(oc, oc) - s.w * s.w;
    float disc = b * b - c;
    float root = sqrt(max(disc, 0.0));
    float t = -b - root > EPSILON ? -b - root : -b + root;
    return disc < 0.0 || t <= EPSILON ? vec4(-1.0) : vec4((o + d * t - s.xyz) / s.w, t);
}

vec4 intersect_plane(vec4 q, vec3 o, vec3 d) {
    float denom = dot(q.xyz, d);
    float t = (q.w - dot(q.xyz, o)) / denom;
    return abs(denom) < 1e-9 || !(t > EPSILON) ? vec4(-1.0) : vec4(q.xyz, t);
}

vec4 intersect_box(vec3 lo, vec3 hi, vec3 o, vec3 d) {
    vec3 inv = 1.0 / d;
    vec3 t0 = (lo - o) * inv;
    vec3 t1 = (hi - o) * inv;
    vec3 near = min(t0, t1);
    vec3 far = max(t0, t1);
    float t_near = max(max(near.x, near.y), near.z);
    float t_far = min(min(far.x, far.y), far.z);
    if (t_near > t_far || t_far <= EPSILON) {
        return vec4(-1.0);
    }
    float t = t_near > EPSILON ? t_near : t_far;
    vec3 centre = (lo + hi) * 0.5;
    vec3 half_size = max((hi - lo) * 0.5, vec3(1e-9));
    vec3 local = (o + d * t - centre) / half_size;
    vec3 m = abs(local);
    vec3 n;
    if (m.x >= m.y && m.x >= m.z) {
        n = vec3(sign(local.x), 0.0, 0.0);
    } else if (m.y >= m.z) {
        n = vec3(0.0, sign(local.y), 0.0);
    } else {
        n = vec3(0.0, 0.0, sign(local.z));
    }
    return vec4(n, t);
}
