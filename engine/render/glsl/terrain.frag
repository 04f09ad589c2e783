// Lit ground with a 0.5 m checker and 1 m grid lines, so slopes and steps read.
in vec3 v_position_ws;
in vec3 v_normal_ws;

uniform vec3 u_light_dir;
uniform vec3 u_eye_ws;

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal_ws);
    vec2 cell = floor(v_position_ws.xz * 2.0);
    float checker = mod(cell.x + cell.y, 2.0);
    vec3 base = mix(vec3(0.55, 0.62, 0.50), vec3(0.47, 0.55, 0.43), checker);
    vec2 f = abs(fract(v_position_ws.xz + 0.5) - 0.5) / fwidth(v_position_ws.xz);
    float line = 1.0 - clamp(min(f.x, f.y), 0.0, 1.0);
    base = mix(base, vec3(0.25, 0.30, 0.25), 0.6 * line);
    float diffuse = max(dot(n, u_light_dir), 0.0);
    vec3 colour = base * (0.4 + 0.6 * diffuse);
    float fog = clamp((length(u_eye_ws - v_position_ws) - 30.0) / 60.0, 0.0, 0.7);
    frag_color = vec4(mix(colour, vec3(0.70, 0.78, 0.86), fog), 1.0);
}
