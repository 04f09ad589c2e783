in vec3 position;
in vec3 normal;
in vec2 uv;
in uvec4 joints;
in vec4 weights;

uniform mat4 u_view_proj;

out vec3 v_position_ws;
out vec3 v_normal_ws;
out vec2 v_uv;

void main() {
    vec3 p, n;
    skin(position, normal, joints, weights, p, n);
    v_position_ws = p;
    v_normal_ws = n;
    v_uv = uv;
    gl_Position = u_view_proj * vec4(p, 1.0);
}
