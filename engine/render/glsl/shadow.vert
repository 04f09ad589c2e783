// A soft round blob lying on the ground under a point (a foot, the pelvis), one per instance.
in vec2 corner;          // (-1..1, -1..1)
in vec3 center_ws;       // ground point under the shadow caster
in vec3 ground_normal;
in vec2 radius_strength; // radius (m), opacity

uniform mat4 u_view_proj;

out vec2 v_corner;
out float v_strength;

void main() {
    vec3 n = normalize(ground_normal);
    vec3 t = normalize(cross(n, abs(n.z) < 0.9 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0)));
    vec3 b = cross(t, n);
    vec3 p = center_ws + 0.005 * n + radius_strength.x * (corner.x * t + corner.y * b);
    v_corner = corner;
    v_strength = radius_strength.y;
    gl_Position = u_view_proj * vec4(p, 1.0);
}
