// GLSL sources of the renderer's passes (OpenGL 3.3 core), as raw strings.
#pragma once

namespace dronesim::shaders {

// Instanced: per instance a model matrix (locations 2-5), a colour and an emissive factor. The
// meshes are indexed, their vertices shared by the triangles that meet there (positions only), so
// a vertex is shaded once, not once per triangle: the fragment shader takes the face's normal from
// the derivatives of the world position instead (the meshes are flat-shaded).
inline constexpr const char* kMeshVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 2) in mat4 i_model;
layout(location = 6) in vec3 i_color;
layout(location = 7) in float i_emissive;
uniform mat4 u_view_proj, u_light_vp;
out vec3 v_world; out vec4 v_light; out vec3 v_color; out float v_emissive;
void main() {
  vec4 w = i_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_light = u_light_vp * w;
  v_color = i_color;
  v_emissive = i_emissive;
  gl_Position = u_view_proj * w;
})";

// The 3x3 PCF shadow lookup, shared by the drones' and the ground's fragment shaders.
inline constexpr const char* kShadowGlsl = R"(
float shadow() {
  if (u_shadows == 0) return 1.0;
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  if (p.x < 0.0 || p.x > 1.0 || p.y < 0.0 || p.y > 1.0 || p.z > 1.0) return 1.0;
  float s = 0.0;
  vec2 texel = 1.0 / vec2(textureSize(u_shadow_map, 0));
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j) s += texture(u_shadow_map, vec3(p.xy + vec2(i, j) * texel, p.z - 0.0015));
  return s / 9.0;
}
)";

// Drones and markers: Lambert + Blinn-Phong, shadowed.
inline constexpr const char* kMeshFSHead = R"(#version 330 core
in vec3 v_world; in vec4 v_light; in vec3 v_color; in float v_emissive;
uniform vec3 u_light_dir, u_eye;
uniform int u_shadows;
uniform sampler2DShadow u_shadow_map;
out vec4 frag;
)";
inline constexpr const char* kMeshFS = R"(
void main() {
  // The face's normal: both screen derivatives of a point on a plane lie in the plane (exact for a
  // flat triangle, and correct under any scaling of the instance).
  vec3 n = normalize(cross(dFdx(v_world), dFdy(v_world)));
  vec3 to_eye = normalize(u_eye - v_world);
  if (dot(n, to_eye) < 0.0) n = -n;  // the derivatives' normal may face either way: toward the eye
  vec3 l = normalize(-u_light_dir);
  float diffuse = max(dot(n, l), 0.0);
  float spec = pow(max(dot(n, normalize(l + to_eye)), 0.0), 32.0) * 0.25;
  float sh = shadow();
  vec3 lit = v_color * (0.35 + 0.65 * diffuse * sh) + vec3(spec * sh);
  frag = vec4(mix(lit, v_color, v_emissive), 1.0);
})";

// The ground (z = 0, normal +z): a 1 m grid with 5 m major lines (antialiased by the screen-space
// derivative of the position, taken once), fading into the horizon colour, lit by the sun. Only
// fragments inside the drones' shadow footprint run the 3x3 PCF lookup (SHADOWED 1); on software
// GL (llvmpipe) a shader runs every instruction of both sides of a branch, so the rest of the
// ground is drawn by a variant without it (SHADOWED 0) rather than by a branch in one shader.
inline constexpr const char* kGroundVS = R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj, u_light_vp;
out vec3 v_world; out vec4 v_light;
void main() {
  v_world = a_pos;
  v_light = u_light_vp * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
})";
inline constexpr const char* kGroundFSHead = R"(
in vec3 v_world; in vec4 v_light;
uniform vec3 u_eye, u_color;
uniform float u_diffuse;  // max(dot(e_z, -light_dir), 0): the same for every ground fragment
uniform int u_shadows;
uniform sampler2DShadow u_shadow_map;
out vec4 frag;
)";
inline constexpr const char* kGroundFS = R"(
void main() {
  vec2 g = v_world.xy;
  vec2 w = fwidth(g);
  vec2 f1 = abs(fract(g - 0.5) - 0.5) / w;
  vec2 f5 = abs(fract(g / 5.0 - 0.5) - 0.5) / (w / 5.0);
  float line = 1.0 - min(min(f1.x, f1.y), 1.0);
  float major = 1.0 - min(min(f5.x, f5.y), 1.0);
  vec3 base = mix(u_color, vec3(0.35, 0.4, 0.35), 0.45 * line);
  base = mix(base, vec3(0.25, 0.28, 0.25), 0.6 * major);
  float fade = clamp(length(v_world.xy - u_eye.xy) / 60.0, 0.0, 1.0);
  base = mix(base, vec3(0.72, 0.8, 0.86), fade * fade);
#if SHADOWED
  float sh = shadow();
#else
  float sh = 1.0;
#endif
  frag = vec4(base * (0.35 + 0.65 * u_diffuse * sh), 1.0);
})";

inline constexpr const char* kDepthVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 2) in mat4 i_model;
uniform mat4 u_light_vp;
void main() { gl_Position = u_light_vp * i_model * vec4(a_pos, 1.0); })";
inline constexpr const char* kDepthFS = R"(#version 330 core
void main() {})";
// Rectangles of the shadow map set to the far depth (the map's clear value), positions in its
// normalised coordinates.
inline constexpr const char* kFarVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
void main() { gl_Position = vec4(a_pos.xy, 1.0, 1.0); })";

inline constexpr const char* kSkyVS = R"(#version 330 core
uniform mat4 u_inv_view_proj;
out vec3 v_dir;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
  vec4 far = u_inv_view_proj * vec4(p, 1.0, 1.0);
  vec4 near = u_inv_view_proj * vec4(p, -1.0, 1.0);
  v_dir = far.xyz / far.w - near.xyz / near.w;
  gl_Position = vec4(p, 1.0, 1.0);  // at the far plane: drawn last, only where nothing else is
})";
inline constexpr const char* kSkyFS = R"(#version 330 core
in vec3 v_dir; out vec4 frag;
void main() {
  float h = clamp(normalize(v_dir).z, 0.0, 1.0);
  frag = vec4(mix(vec3(0.78, 0.85, 0.92), vec3(0.32, 0.52, 0.82), pow(h, 0.6)), 1.0);
})";

inline constexpr const char* kLineVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
void main() { gl_Position = u_view_proj * vec4(a_pos, 1.0); })";
inline constexpr const char* kLineFS = R"(#version 330 core
uniform vec3 u_color; out vec4 frag;
void main() { frag = vec4(u_color, 1.0); })";

}  // namespace dronesim::shaders
