in vec3 v_value;
out vec4 frag_color;

void main() {
    frag_color = vec4(v_value, 1.0);
}
