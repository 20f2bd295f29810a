#version 460
#extension GL_GOOGLE_include_directive : require
#include "lit.glsl"

// The three point lights only. The spark's lights live in lit_sparks.frag: on
// lavapipe their loop, even run zero times, more than doubles a frame of ex1
// (docs/PERFORMANCE.md), so scenes without them never pay for it.

void main() {
    out_color = vec4(lit_color(facing_normal()), 1.0);
}
