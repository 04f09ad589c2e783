// Bright, softly lit, fading toward the top (markers should read from afar and not hide what is behind).
in vec3 v_normal_ws;
in vec4 v_color;
in float v_up;

uniform vec3 u_light_dir;
uniform float u_fade;  // alpha kept at the top, 0..1

out vec4 frag_color;

void main() {
    vec3 n = normalize(v_normal_ws);
    float light = 0.7 + 0.3 * abs(dot(n, u_light_dir));
    frag_color = vec4(v_color.rgb * light, v_color.a * mix(1.0, u_fade, v_up));
}
