// Blinn-Phong with the three point lights, evaluated per fragment in linear colour;
// the sRGB target encodes on write. Shared by lit.frag and lit_sparks.frag.

#include "frame.glsl"

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;

layout(location = 0) out vec4 out_color;

// The normal on the side of the surface the camera sees.
vec3 facing_normal() {
    vec3 n = normalize(world_normal);
    return gl_FrontFacing ? n : -n;
}

vec3 lit_color(vec3 n) {
    vec3 to_eye = normalize(frame.camera_position.xyz - world_position);
    vec3 color = draw.emission.rgb;
    for (int i = 0; i < 3; ++i) {
        vec3 to_light = normalize(frame.lights[i].position.xyz - world_position);
        vec3 halfway = normalize(to_light + to_eye);
        float lambert = max(dot(n, to_light), 0.0);
        float highlight = lambert > 0.0 ? pow(max(dot(n, halfway), 0.0), draw.specular.a) : 0.0;
        vec3 light = frame.lights[i].color.rgb;
        color += light * (draw.ambient.rgb + draw.diffuse.rgb * lambert + draw.specular.rgb * highlight);
    }
    return color;
}
