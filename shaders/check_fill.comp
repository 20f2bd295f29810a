#version 460
// Checks of the gpu crate (tests/gpu_features.rs): mode 0 writes i * scale + 1,
// mode 1 doubles what is there, so the second dispatch needs the first one's writes.
#extension GL_GOOGLE_include_directive : require
#include "interface/check_fill.glsl"
layout(local_size_x = 64) in;
layout(set = 0, binding = VALUES_BINDING) buffer Values { uint values[]; };
layout(push_constant) uniform Push {
    uint count;
    uint scale;
    uint mode;
};

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= count) {
        return;
    }
    values[i] = mode == 0u ? i * scale + 1u : values[i] * 2u;
}
