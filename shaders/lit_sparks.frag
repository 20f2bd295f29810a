#version 460
#extension GL_GOOGLE_include_directive : require
#include "lit.glsl"
#include "spark_lights.glsl"

// lit.frag plus the spark's lights, per fragment (full detail).

void main() {
    vec3 n = facing_normal();
    vec3 color = lit_color(n) + draw.diffuse.rgb * spark_light(world_position, n);
    out_color = vec4(color, 1.0);
}
