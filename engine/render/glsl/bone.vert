// One bone shape per (walker, joint), placed by a per-instance matrix.
in vec3 position;
in vec3 normal;
in vec4 bone_ws0;  // the bone's world matrix, column by column
in vec4 bone_ws1;
in vec4 bone_ws2;
in vec4 bone_ws3;

uniform mat4 u_view_proj;

out vec3 v_position_ws;
out vec3 v_normal_ws;
out vec2 v_uv;

void main() {
    mat4 bone_ws = mat4(bone_ws0, bone_ws1, bone_ws2, bone_ws3);
    vec4 p = bone_ws * vec4(position, 1.0);
    v_position_ws = p.xyz;
    v_normal_ws = normalize(transpose(inverse(mat3(bone_ws))) * normal);
    v_uv = vec2(0.0);
    gl_Position = u_view_proj * p;
}
