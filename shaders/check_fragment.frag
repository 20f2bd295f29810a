#version 460
// Checks of the gpu crate: a fragment shader that samples an image into the colour
// attachment and writes its own coordinates into a storage image.
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = 0) uniform sampler2D source;
layout(set = 0, binding = 1, rgba8) uniform writeonly image2D written;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    imageStore(written, p, vec4(float(p.x) / 255.0, float(p.y) / 255.0, 0.5, 1.0));
    out_color = texture(source, uv);
}
