#version 460
#extension GL_GOOGLE_include_directive : require
#include "frame.glsl"

// Blinn-Phong with three point lights, evaluated per fragment in linear colour;
// the sRGB target encodes on write.

layout(location = 0) in vec3 world_position;
layout(location = 1) in vec3 world_normal;

layout(location = 0) out vec4 out_color;

void main() {
    vec3 n = normalize(world_normal);
    vec3 to_eye = normalize(frame.camera_position.xyz - world_position);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 color = draw.emission.rgb;
    for (int i = 0; i < 3; ++i) {
        vec3 to_light = normalize(frame.lights[i].position.xyz - world_position);
        vec3 halfway = normalize(to_light + to_eye);
        float lambert = max(dot(n, to_light), 0.0);
        float highlight = lambert > 0.0 ? pow(max(dot(n, halfway), 0.0), draw.specular.a) : 0.0;
        vec3 light = frame.lights[i].color.rgb;
        color += light * (draw.ambient.rgb + draw.diffuse.rgb * lambert + draw.specular.rgb * highlight);
    }
    for (int i = 0; i < frame.spark_light_count.x; ++i) {
        vec3 to_light = frame.spark_lights[i].position.xyz - world_position;
        float d2 = dot(to_light, to_light);
        float lambert = max(dot(n, to_light * inversesqrt(max(d2, 1e-8))), 0.0);
        color += frame.spark_lights[i].color.rgb * draw.diffuse.rgb * lambert / (1.0 + d2);
    }
    out_color = vec4(color, 1.0);
}
