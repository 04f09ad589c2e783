// sRGB transfer functions (IEC 61966-2-1), the same as engine/maths/color.py: colours given for the
// screen are decoded to linear, light is added up in linear values, the result is encoded for the screen.
vec3 srgb_to_linear(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

vec3 linear_to_srgb(vec3 c) {
    c = clamp(c, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(0.0031308, c));
}

// The scene's light (engine/render/lighting.py): a sun and a sky above a ground, in linear units.
uniform vec3 u_light_dir;      // unit vector toward the sun, world space
uniform vec3 u_sun;            // sun radiance times pi (a white surface facing it reflects this)
uniform vec3 u_sky;            // light from the sky above (a surface facing up reflects this)
uniform vec3 u_ground_light;   // light bounced off the ground (a surface facing down)

vec3 irradiance(vec3 n) {
    float up = 0.5 + 0.5 * n.y;
    return u_sun * max(dot(n, u_light_dir), 0.0) + mix(u_ground_light, u_sky, up);
}
