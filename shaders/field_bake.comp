#version 460
// The clouds' density at each voxel of a box of the bake's grid, from their balls:
// each invocation sums the balls binned to its voxel's brick, cloud by cloud, takes
// the densest cloud's density (a smoothstep past its threshold): the clouds' coarse
// shape, which the march erodes at each sample (`clouds::volume::Volume::densities`
// is the reference).
#extension GL_GOOGLE_include_directive : require
#include "interface/field_bake.glsl"

layout(local_size_x = FIELD_TILE, local_size_y = FIELD_TILE, local_size_z = FIELD_TILE) in;

layout(set = 0, binding = PARAMS_BINDING) uniform Given { FieldParams given; };
layout(set = 0, binding = BALLS_BINDING) readonly buffer Balls { FieldBall balls[]; };
layout(set = 0, binding = OFFSETS_BINDING) readonly buffer Offsets { uint offsets[]; };
layout(set = 0, binding = INDICES_BINDING) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = DENSITY_BINDING) writeonly buffer Density { float density[]; };

// `clouds::FieldFunction::profile` at a^2.
float profile(uint function, float a2) {
    if (a2 >= 1.0) {
        return 0.0;
    }
    if (function == 0u) {
        return 1.0 / (16.0 * max(a2, 1e-12));
    }
    if (function == 1u) {
        float a4 = a2 * a2;
        return 1.0 - 4.0 / 9.0 * a4 * a2 + 17.0 / 9.0 * a4 - 22.0 / 9.0 * a2;
    }
    float b = 1.0 - a2;
    return b * b * b;
}

// `clouds::volume::density_of_field`.
float density_of_field(float field, float threshold, float edge) {
    float t = clamp((field - threshold) / max(edge * threshold, 1e-6), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

void main() {
    uvec3 local = gl_GlobalInvocationID;
    if (any(greaterThanEqual(local, given.extent.xyz))) {
        return;
    }
    uvec3 v = given.origin.xyz + local;
    vec3 p = given.lo.xyz + (vec3(v) + 0.5) * given.voxel.xyz;
    uvec3 b = v / FIELD_BRICK;
    uint brick = b.x + given.bricks.x * (b.y + given.bricks.y * b.z);
    float edge = given.lo.w;
    float d = 0.0;
    float sum = 0.0;
    uint cloud = 0xFFFFFFFFu;
    float threshold = 1.0;
    for (uint k = offsets[brick]; k < offsets[brick + 1u]; k++) {
        FieldBall ball = balls[indices[k]];
        if (ball.cloud.x != cloud) {
            if (cloud != 0xFFFFFFFFu) {
                d = max(d, density_of_field(sum, threshold, edge));
            }
            cloud = ball.cloud.x;
            threshold = uintBitsToFloat(ball.cloud.z);
            sum = 0.0;
        }
        vec3 r = p - ball.center.xyz;
        sum += profile(ball.cloud.y, dot(r, r) / ball.center.w);
    }
    if (cloud != 0xFFFFFFFFu) {
        d = max(d, density_of_field(sum, threshold, edge));
    }
    uvec3 e = given.extent.xyz;
    density[local.x + e.x * (local.y + e.y * local.z)] = d;
}
