in vec2 v_corner;
in float v_strength;
out vec4 frag_color;

void main() {
    float r = length(v_corner);
    float a = v_strength * (1.0 - smoothstep(0.35, 1.0, r));
    if (a <= 0.002) {
        discard;
    }
    frag_color = vec4(0.0, 0.0, 0.0, a);
}
