// Lit ground with a 0.5 m checker and 1 m grid lines, so slopes and steps read; highlight rings painted on.
in vec3 v_position_ws;
in vec3 v_normal_ws;

uniform vec3 u_light_dir;
uniform vec3 u_eye_ws;
const int MAX_RINGS = 16;       // engine/render/highlight.py MAX_RINGS
uniform vec4 u_rings[MAX_RINGS];        // centre x, centre z, radius, dashed (1) or solid (0)
uniform vec3 u_ring_colors[MAX_RINGS];  // display RGB
uniform int u_ring_count;
uniform float u_ring_width;             // band width over the radius

out vec4 frag_color;

// A ring band around each highlighted walker: its colour in the middle, a dark rim on either side.
vec3 paint_rings(vec3 colour) {
    for (int i = 0; i < u_ring_count; ++i) {
        vec2 d = v_position_ws.xz - u_rings[i].xy;
        float r = length(d);
        float half_width = 0.5 * u_ring_width * u_rings[i].z;
        float aa = max(fwidth(r), 1e-4);
        float inside = half_width - abs(r - u_rings[i].z);        // > 0 within the band
        float band = clamp(inside / aa + 0.5, 0.0, 1.0);
        float core = clamp((inside - 0.3 * half_width) / aa + 0.5, 0.0, 1.0);
        if (u_rings[i].w > 0.5) {
            float turns = atan(d.y, d.x) / 6.2831853 + 0.5;
            float dash = 0.5 - abs(fract(turns * 12.0) - 0.3);   // > 0 on the dash
            float daa = max(fwidth(turns * 12.0), 1e-4);
            band *= clamp(dash / daa, 0.0, 1.0);
            core *= clamp((dash - 0.05) / daa, 0.0, 1.0);
        }
        colour = mix(colour, mix(0.2 * u_ring_colors[i], u_ring_colors[i], core), 0.95 * band);
    }
    return colour;
}

void main() {
    vec3 n = normalize(v_normal_ws);
    vec2 cell = floor(v_position_ws.xz * 2.0);
    float checker = mod(cell.x + cell.y, 2.0);
    vec3 base = mix(vec3(0.55, 0.62, 0.50), vec3(0.47, 0.55, 0.43), checker);
    vec2 f = abs(fract(v_position_ws.xz + 0.5) - 0.5) / fwidth(v_position_ws.xz);
    float line = 1.0 - clamp(min(f.x, f.y), 0.0, 1.0);
    base = mix(base, vec3(0.25, 0.30, 0.25), 0.6 * line);
    float diffuse = max(dot(n, u_light_dir), 0.0);
    vec3 colour = paint_rings(base * (0.4 + 0.6 * diffuse));
    float fog = clamp((length(u_eye_ws - v_position_ws) - 30.0) / 60.0, 0.0, 0.7);
    frag_color = vec4(mix(colour, vec3(0.70, 0.78, 0.86), fog), 1.0);
}
