// The fragment side of per-fragment lighting, shared by lit.frag and lit_sparks.frag.

#include "frame.glsl"
#include "blinn_phong.glsl"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;

layout(location = 0) out vec4 out_color;

// The normal on the side of the surface the camera sees.
vec3 facing_normal() {
    vec3 n = normalize(world_normal);
    return gl_FrontFacing ? n : -n;
}

vec3 lit_color(vec3 n) {
    return blinn_phong(world_position, n);
}
