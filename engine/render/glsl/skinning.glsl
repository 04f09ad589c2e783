// Skinning functions shared by every skinned vertex shader (the drawing one and the readback one).
// The palette is a flat array of vec4 texels in an RGBA32F texture, see engine/render/palette.py:
// joint j of instance i of a batch starting at joint u_palette_offset is at texel
// (u_palette_offset + i * u_joint_count + j) * u_texels_per_joint.
uniform sampler2D u_palette;
uniform int u_palette_width;
uniform int u_palette_offset;
uniform int u_joint_count;
uniform int u_texels_per_joint;  // 4: LBS matrix columns; 3: DQS real + dual quaternion, scale
uniform int u_skinning;          // 0: linear blend, 1: dual quaternion

vec4 palette_texel(int index) {
    return texelFetch(u_palette, ivec2(index % u_palette_width, index / u_palette_width), 0);
}

int joint_texel(uint joint) {
    return (u_palette_offset + gl_InstanceID * u_joint_count + int(joint)) * u_texels_per_joint;
}

mat4 joint_matrix(uint joint) {
    int t = joint_texel(joint);
    return mat4(palette_texel(t), palette_texel(t + 1), palette_texel(t + 2), palette_texel(t + 3));
}

vec3 quat_rotate(vec4 q, vec3 v) {
    vec3 t = 2.0 * cross(q.xyz, v);
    return v + q.w * t + cross(q.xyz, t);
}

// The inverse transpose of a 3x3 matrix up to a positive factor: its cofactor matrix times sign(det).
// Three cross products instead of a general inverse (the normal is normalised afterwards anyway).
mat3 inverse_transpose_direction(mat3 a) {
    mat3 cof = mat3(cross(a[1], a[2]), cross(a[2], a[0]), cross(a[0], a[1]));
    return dot(a[0], cof[0]) < 0.0 ? -cof : cof;
}

// Linear blend: v' = (sum w_k T_k) v; normals by the inverse transpose of the blended matrix.
void skin_linear(vec3 p, vec3 n, uvec4 joints, vec4 weights, out vec3 p_out, out vec3 n_out) {
    mat4 m = weights.x * joint_matrix(joints.x) + weights.y * joint_matrix(joints.y)
           + weights.z * joint_matrix(joints.z) + weights.w * joint_matrix(joints.w);
    p_out = (m * vec4(p, 1.0)).xyz;
    n_out = normalize(inverse_transpose_direction(mat3(m)) * n);
}

// Dual quaternion: blend (real, dual) with hemisphere alignment to the first influence, normalise,
// scale the point by the blended joint scale, rotate by the real part, translate by 2 * dual * conj(real).
void skin_dual_quaternion(vec3 p, vec3 n, uvec4 joints, vec4 weights, out vec3 p_out, out vec3 n_out) {
    vec4 r0 = palette_texel(joint_texel(joints.x));
    vec4 real = vec4(0.0);
    vec4 dual = vec4(0.0);
    float scale = 0.0;
    for (int k = 0; k < 4; ++k) {
        int t = joint_texel(joints[k]);
        vec4 r = palette_texel(t);
        float w = dot(r, r0) < 0.0 ? -weights[k] : weights[k];
        real += w * r;
        dual += w * palette_texel(t + 1);
        scale += weights[k] * palette_texel(t + 2).x;
    }
    p *= scale;
    float len = length(real);
    real /= len;
    dual /= len;
    vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz - cross(dual.xyz, real.xyz));
    p_out = quat_rotate(real, p) + t;
    n_out = normalize(quat_rotate(real, n));
}

void skin(vec3 p, vec3 n, uvec4 joints, vec4 weights, out vec3 p_out, out vec3 n_out) {
    if (u_skinning == 1) {
        skin_dual_quaternion(p, n, joints, weights, p_out, n_out);
    } else {
        skin_linear(p, n, joints, weights, p_out, n_out);
    }
}
