#version 460
// Checks of the gpu crate: reads every texel of a 2-D and a 3-D image through
// combined image-samplers (nearest, at texel centres) into a buffer.
#extension GL_GOOGLE_include_directive : require
#include "interface/check_sample.glsl"
layout(local_size_x = 1) in;
layout(set = 0, binding = FLAT_BINDING) uniform sampler2D flat_image;
layout(set = 0, binding = VOLUME_BINDING) uniform sampler3D volume;
layout(set = 0, binding = TEXELS_BINDING) buffer Texels { vec4 texels[]; };
layout(push_constant) uniform Push {
    uvec4 flat_size;
    uvec4 volume_size;
};

void main() {
    uint n = 0u;
    for (uint y = 0u; y < flat_size.y; y++) {
        for (uint x = 0u; x < flat_size.x; x++) {
            texels[n++] = texture(flat_image, (vec2(x, y) + 0.5) / vec2(flat_size.xy));
        }
    }
    for (uint z = 0u; z < volume_size.z; z++) {
        for (uint y = 0u; y < volume_size.y; y++) {
            for (uint x = 0u; x < volume_size.x; x++) {
                texels[n++] = texture(volume, (vec3(x, y, z) + 0.5) / vec3(volume_size.xyz));
            }
        }
    }
}
