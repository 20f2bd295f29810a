#version 460
#extension GL_GOOGLE_include_directive : require
#include "lit.glsl"

// lit.frag plus the spark's lights as lit_sparks_vertex.vert summed them per vertex.

layout(location = 2) in vec3 spark_light_sum;

void main() {
    vec3 color = lit_color(facing_normal()) + draw.diffuse.rgb * spark_light_sum;
    out_color = vec4(color, 1.0);
}
