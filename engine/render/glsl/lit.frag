// Skins and bones: diffuse texture times base colour, lit by sun and sky in linear values, a soft
// highlight, the emissive colour (and texture) added, encoded to sRGB for the screen.
in vec3 v_position_ws;
in vec3 v_normal_ws;
in vec2 v_uv;

uniform vec3 u_eye_ws;
uniform vec4 u_color;          // linear RGB, alpha
uniform vec3 u_emissive;       // linear RGB
uniform sampler2D u_texture;   // sRGB texture: the sampler returns linear values
uniform int u_has_texture;
uniform sampler2D u_emissive_texture;
uniform int u_has_emissive_texture;
uniform float u_specular;      // highlight strength, linear

out vec4 frag_color;

void main() {
    vec4 base = u_color;
    if (u_has_texture == 1) {
        base *= texture(u_texture, v_uv);
    }
    vec3 emissive = u_emissive;
    if (u_has_emissive_texture == 1) {
        emissive *= texture(u_emissive_texture, v_uv).rgb;
    }
    vec3 n = normalize(v_normal_ws);
    if (!gl_FrontFacing) {
        n = -n;
    }
    vec3 v = normalize(u_eye_ws - v_position_ws);
    float facing = max(dot(n, u_light_dir), 0.0);
    float highlight = facing > 0.0 ? pow(max(dot(reflect(-u_light_dir, n), v), 0.0), 24.0) : 0.0;
    vec3 colour = base.rgb * irradiance(n) + u_specular * highlight * u_sun + emissive;
    frag_color = vec4(linear_to_srgb(colour), 1.0);
}
