// Shared by every scene shader: the per-frame uniforms (set 0, FRAME_BINDING) and the
// per-draw push constants (128 bytes, the minimum every Vulkan device offers).

// `GpuLight`, `FrameUniforms` (with spark_lights, the spark's own lights in ex5a to
// ex5c with the glow on: diffuse only, falling off with distance) and `DrawPush` come
// from shaders/interface.rs.
#include "interface/raster.glsl"

layout(set = 0, binding = FRAME_BINDING) uniform Frame { FrameUniforms frame; };

layout(push_constant) uniform Draw { DrawPush draw; };
