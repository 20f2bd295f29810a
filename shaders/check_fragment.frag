#version 460
// Checks of the gpu crate: a fragment shader that samples an image into the colour
// attachment and writes its own coordinates into a storage image.
#extension GL_GOOGLE_include_directive : require
#include "interface/check_fragment.glsl"
layout(location = 0) in vec2 uv;
layout(location = 0) out vec4 out_color;
layout(set = 0, binding = SOURCE_BINDING) uniform sampler2D source;
layout(set = 0, binding = WRITTEN_BINDING, rgba8) uniform writeonly image2D written;

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    imageStore(written, p, vec4(float(p.x) / 255.0, float(p.y) / 255.0, 0.5, 1.0));
    out_color = texture(source, uv);
}
