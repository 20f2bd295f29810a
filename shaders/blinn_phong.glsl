// Blinn-Phong with the three point lights, in linear colour (the sRGB target encodes
// on write): the draw's material at `position` with unit normal `n`. Needs frame.glsl.
// Evaluated per fragment at full detail (lit.glsl), per vertex at reduced detail
// (lit_vertex.vert).

vec3 blinn_phong(vec3 position, vec3 n) {
    vec3 to_eye = normalize(frame.camera_position.xyz - position);
    vec3 color = draw.emission.rgb;
    for (int i = 0; i < 3; ++i) {
        vec3 to_light = normalize(frame.lights[i].position.xyz - position);
        vec3 halfway = normalize(to_light + to_eye);
        float lambert = max(dot(n, to_light), 0.0);
        float highlight = lambert > 0.0 ? pow(max(dot(n, halfway), 0.0), draw.specular.a) : 0.0;
        vec3 light = frame.lights[i].color.rgb;
        color += light * (draw.ambient.rgb + draw.diffuse.rgb * lambert + draw.specular.rgb * highlight);
    }
    return color;
}
