// A unit cylinder per instance, scaled to the marker's radius and height and moved to its base.
in vec3 position;
in vec3 normal;
in vec3 base_ws;
in vec2 radius_height;
in vec4 color;

uniform mat4 u_view_proj;

out vec3 v_normal_ws;
out vec4 v_color;
out float v_up;  // 0 at the bottom, 1 at the top

void main() {
    vec3 p = base_ws + vec3(position.x * radius_height.x, position.y * radius_height.y,
                            position.z * radius_height.x);
    v_normal_ws = normal;
    v_color = color;
    v_up = position.y;
    gl_Position = u_view_proj * vec4(p, 1.0);
}
