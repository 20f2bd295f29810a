// Shared by every scene shader: the per-frame uniforms (set 0, binding 0) and the
// per-draw push constants (128 bytes, the minimum every Vulkan device offers).

struct PointLight {
    vec4 position; // xyz world position, w unused
    vec4 color;    // rgb intensity, w unused
};

// The spark's own lights (ex5a to ex5c with the glow on): diffuse only, falling off
// with distance.
const int MAX_SPARK_LIGHTS = 16;

layout(set = 0, binding = 0) uniform Frame {
    mat4 view_proj;
    vec4 camera_position;
    PointLight lights[3];
    PointLight spark_lights[MAX_SPARK_LIGHTS];
    ivec4 spark_light_count; // x
} frame;

layout(push_constant) uniform Draw {
    mat4 model;
    vec4 ambient;
    vec4 diffuse;
    vec4 specular; // rgb, a = shininess
    vec4 emission;
} draw;
