#version 460

// The colour lit_vertex.vert or lit_sparks_vertex.vert lit at the vertices.

layout(location = 0) in vec3 vertex_color;

layout(location = 0) out vec4 out_color;

void main() {
    out_color = vec4(vertex_color, 1.0);
}
