// Writes each skinned vertex to its own pixel of a float target, for comparison with the CPU reference.
in vec3 position;
in vec3 normal;
in uvec4 joints;
in vec4 weights;

uniform int u_vertex_count;
uniform ivec2 u_target_size;
uniform int u_output;  // 0: position, 1: normal

out vec3 v_value;

void main() {
    vec3 p, n;
    skin(position, normal, joints, weights, p, n);
    v_value = u_output == 0 ? p : n;
    int index = gl_InstanceID * u_vertex_count + gl_VertexID;
    vec2 pixel = vec2(index % u_target_size.x, index / u_target_size.x) + 0.5;
    gl_Position = vec4(pixel / vec2(u_target_size) * 2.0 - 1.0, 0.0, 1.0);
    gl_PointSize = 1.0;
}
