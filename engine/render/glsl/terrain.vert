in vec3 position;
in vec3 normal;

uniform mat4 u_view_proj;

out vec3 v_position_ws;
out vec3 v_normal_ws;

void main() {
    v_position_ws = position;
    v_normal_ws = normal;
    gl_Position = u_view_proj * vec4(position, 1.0);
}
