// Lit ground with a 0.5 m checker and 1 m grid lines, so slopes and steps read; highlight rings painted
// on; fog toward the sky's colour hides the far ground (and the mesh's edge). Linear light, sRGB out.
in vec3 v_position_ws;
in vec3 v_normal_ws;

uniform vec3 u_eye_ws;
uniform vec3 u_fog_color;      // linear RGB of the sky at the horizon
uniform vec2 u_fog_range;      // distance from the eye where fog starts, where it is complete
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
        vec3 ring = srgb_to_linear(u_ring_colors[i]);
        colour = mix(colour, mix(0.05 * ring, ring, core), band);
    }
    return colour;
}

// Coordinates of the pattern on the surface: across the ground, or up a wall (a riser, the stair
// hill's sides), so walls get squares rather than the ground's checker drawn down them as stripes.
vec2 surface_uv(vec3 p, vec3 n) {
    if (abs(n.y) >= 0.6) {
        return p.xz;
    }
    return abs(n.x) > abs(n.z) ? vec2(p.z, p.y) : vec2(p.x, p.y);
}

void main() {
    vec3 n = normalize(v_normal_ws);
    vec2 uv = surface_uv(v_position_ws, n);
    vec2 cell = floor(uv * 2.0);
    float far = clamp(2.0 * max(fwidth(uv.x), fwidth(uv.y)) - 0.5, 0.0, 1.0);  // cells under 2 pixels
    float checker = mix(mod(cell.x + cell.y, 2.0), 0.5, far);
    vec3 base = srgb_to_linear(mix(vec3(0.55, 0.62, 0.50), vec3(0.47, 0.55, 0.43), checker));
    vec2 f = abs(fract(uv + 0.5) - 0.5) / fwidth(uv);
    float line = (1.0 - clamp(min(f.x, f.y), 0.0, 1.0)) * (1.0 - far);
    base = mix(base, srgb_to_linear(vec3(0.25, 0.30, 0.25)), 0.6 * line);
    vec3 colour = paint_rings(base * irradiance(n));
    float fog = smoothstep(u_fog_range.x, u_fog_range.y, length(u_eye_ws - v_position_ws));
    frag_color = vec4(linear_to_srgb(mix(colour, u_fog_color, fog)), 1.0);
}
