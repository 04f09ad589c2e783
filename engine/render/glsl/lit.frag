// Phong shading with one directional light; diffuse texture or material colour.
in vec3 v_position_ws;
in vec3 v_normal_ws;
in vec2 v_uv;

uniform vec3 u_light_dir;      // unit vector toward the light, world space
uniform vec3 u_eye_ws;
uniform vec4 u_color;
uniform sampler2D u_texture;
uniform int u_has_texture;

out vec4 frag_color;

void main() {
    vec4 base = u_color;
    if (u_has_texture == 1) {
        base *= texture(u_texture, v_uv);
    }
    vec3 n = normalize(v_normal_ws);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 v = normalize(u_eye_ws - v_position_ws);
    float diffuse = max(dot(n, u_light_dir), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(reflect(-u_light_dir, n), v), 0.0), 24.0) : 0.0;
    vec3 colour = base.rgb * (0.35 + 0.65 * diffuse) + 0.15 * specular;
    frag_color = vec4(colour, 1.0);
}
