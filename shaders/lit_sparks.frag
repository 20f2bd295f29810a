#version 460
#extension GL_GOOGLE_include_directive : require
#include "lit.glsl"

// lit.frag plus the spark's own lights (ex5a to ex5c with the glow on): diffuse
// only, falling off with distance.

void main() {
    vec3 n = facing_normal();
    vec3 color = lit_color(n);
    for (int i = 0; i < frame.spark_light_count.x; ++i) {
        vec3 to_light = frame.spark_lights[i].position.xyz - world_position;
        float d2 = dot(to_light, to_light);
        float lambert = max(dot(n, to_light * inversesqrt(max(d2, 1e-8))), 0.0);
        color += frame.spark_lights[i].color.rgb * draw.diffuse.rgb * lambert / (1.0 + d2);
    }
    out_color = vec4(color, 1.0);
}
