#include "render/renderer.hpp"

#include <epoxy/gl.h>

#include <assimp/Importer.hpp>

#include "config/assets.hpp"
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#ifndef DRONESIM_SOURCE_ROOT
#define DRONESIM_SOURCE_ROOT "."
#endif

namespace dronesim {
namespace {

using Mat4 = Eigen::Matrix4f;
using Vec3 = Eigen::Vector3f;


// Instanced: per instance a model matrix (locations 2-5), a colour and an emissive factor.
const char* kMeshVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in mat4 i_model;
layout(location = 6) in vec3 i_color;
layout(location = 7) in float i_emissive;
uniform mat4 u_view_proj, u_light_vp;
out vec3 v_normal; out vec3 v_world; out vec4 v_light; out vec3 v_color; out float v_emissive;
void main() {
  vec4 w = i_model * vec4(a_pos, 1.0);
  v_world = w.xyz;
  v_normal = mat3(i_model) * a_normal;
  v_light = u_light_vp * w;
  v_color = i_color;
  v_emissive = i_emissive;
  gl_Position = u_view_proj * w;
})";

// The 3x3 PCF shadow lookup, shared by the drones' and the ground's fragment shaders.
const char* kShadowGlsl = R"(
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
const char* kMeshFSHead = R"(#version 330 core
in vec3 v_normal; in vec3 v_world; in vec4 v_light; in vec3 v_color; in float v_emissive;
uniform vec3 u_light_dir, u_eye;
uniform int u_shadows;
uniform sampler2DShadow u_shadow_map;
out vec4 frag;
)";
const char* kMeshFS = R"(
void main() {
  vec3 n = normalize(v_normal);
  vec3 to_eye = normalize(u_eye - v_world);
  if (dot(n, to_eye) < 0.0) n = -n;  // two-sided: the meshes need no consistent winding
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
const char* kGroundVS = R"(
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj, u_light_vp;
out vec3 v_world; out vec4 v_light;
void main() {
  v_world = a_pos;
  v_light = u_light_vp * vec4(a_pos, 1.0);
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
})";
const char* kGroundFSHead = R"(
in vec3 v_world; in vec4 v_light;
uniform vec3 u_eye, u_color;
uniform float u_diffuse;  // max(dot(e_z, -light_dir), 0): the same for every ground fragment
uniform int u_shadows;
uniform sampler2DShadow u_shadow_map;
out vec4 frag;
)";
const char* kGroundFS = R"(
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

const char* kDepthVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 2) in mat4 i_model;
uniform mat4 u_light_vp;
void main() { gl_Position = u_light_vp * i_model * vec4(a_pos, 1.0); })";
const char* kDepthFS = R"(#version 330 core
void main() {})";

const char* kSkyVS = R"(#version 330 core
uniform mat4 u_inv_view_proj;
out vec3 v_dir;
void main() {
  vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
  vec4 far = u_inv_view_proj * vec4(p, 1.0, 1.0);
  vec4 near = u_inv_view_proj * vec4(p, -1.0, 1.0);
  v_dir = far.xyz / far.w - near.xyz / near.w;
  gl_Position = vec4(p, 1.0, 1.0);  // at the far plane: drawn last, only where nothing else is
})";
const char* kSkyFS = R"(#version 330 core
in vec3 v_dir; out vec4 frag;
void main() {
  float h = clamp(normalize(v_dir).z, 0.0, 1.0);
  frag = vec4(mix(vec3(0.78, 0.85, 0.92), vec3(0.32, 0.52, 0.82), pow(h, 0.6)), 1.0);
})";

const char* kLineVS = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_view_proj;
void main() { gl_Position = u_view_proj * vec4(a_pos, 1.0); })";
const char* kLineFS = R"(#version 330 core
uniform vec3 u_color; out vec4 frag;
void main() { frag = vec4(u_color, 1.0); })";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compile error: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader link error: ") + log);
  }
  return p;
}

struct MeshGpu {
  GLuint vao = 0, vbo = 0;
  GLsizei count = 0;
};

/// Uploads interleaved (position, normal) vertices as a triangle list.
MeshGpu upload_mesh(const std::vector<float>& data) {
  MeshGpu g;
  g.count = static_cast<GLsizei>(data.size() / 6);
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glEnableVertexAttribArray(0);
  glEnableVertexAttribArray(1);
  return g;
}

/// Loads every mesh of a file into one flat-shaded vertex buffer (position, normal).
MeshGpu load_mesh(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_GenNormals | aiProcess_JoinIdenticalVertices);
  if (!scene || !scene->mNumMeshes) throw std::runtime_error("cannot load mesh " + path + ": " + importer.GetErrorString());
  std::vector<float> data;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      const aiVector3D& a = mesh->mVertices[face.mIndices[0]];
      const aiVector3D& b = mesh->mVertices[face.mIndices[1]];
      const aiVector3D& c = mesh->mVertices[face.mIndices[2]];
      aiVector3D n = (b - a) ^ (c - a);
      n.Normalize();
      for (const aiVector3D* v : {&a, &b, &c}) data.insert(data.end(), {v->x, v->y, v->z, n.x, n.y, n.z});
    }
  }
  return upload_mesh(data);
}

Mat4 ortho(float half, float near, float far) {
  Mat4 m = Mat4::Identity();
  m(0, 0) = m(1, 1) = 1.0f / half;
  m(2, 2) = -2.0f / (far - near);
  m(2, 3) = -(far + near) / (far - near);
  return m;
}

Mat4 transform(const Eigen::Matrix3f& R, const Vec3& t, const Vec3& scale) {
  Mat4 m = Mat4::Identity();
  m.block<3, 3>(0, 0) = R * scale.asDiagonal();
  m.block<3, 1>(0, 3) = t;
  return m;
}

/// One instance of a mesh: model matrix (column-major), colour, emissive factor.
struct Instance {
  float model[16];
  float color[3];
  float emissive;
};
static_assert(sizeof(Instance) == 20 * sizeof(float));

constexpr double kDetailPixels = 6.0;  ///< arm length on screen below which a drone is drawn simplified
constexpr double kShadowDetailTexels = 3.0;  ///< propeller radius in shadow-map texels below which it casts none

Instance instance(const Mat4& model, const Vec3& color, float emissive) {
  Instance it{};
  std::copy(model.data(), model.data() + 16, it.model);
  std::copy(color.data(), color.data() + 3, it.color);
  it.emissive = emissive;
  return it;
}

}  // namespace

struct Renderer::Gpu {
  GLuint fbo = 0, color = 0, depth = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint mesh_prog = 0, depth_prog = 0, sky_prog = 0, line_prog = 0;
  GLuint empty_vao = 0, line_vao = 0, line_vbo = 0, instance_vbo = 0, ground_vao = 0, ground_vbo = 0;
  MeshGpu body, arm, motor, prop, star;
  // Uniform locations, looked up once.
  GLint mesh_view_proj = -1, mesh_light_vp = -1, mesh_light_dir = -1, mesh_eye = -1, mesh_shadows = -1,
        mesh_shadow_map = -1;
  /// The ground's two variants: [0] without shadows, [1] with the PCF lookup.
  struct GroundProgram {
    GLuint prog = 0;
    GLint view_proj = -1, light_vp = -1, eye = -1, color = -1, diffuse = -1, shadows = -1, shadow_map = -1;
  } ground[2];
  GLint depth_light_vp = -1, sky_inv_view_proj = -1, line_view_proj = -1, line_color = -1;
};

std::string default_mesh_dir() {
  return find_asset("meshes", "");
}

Renderer::Renderer(const RenderOptions& options, const std::string& mesh_dir)
    : options_(options), gpu_(std::make_unique<Gpu>()) {
  Gpu& g = *gpu_;
  make_framebuffer();

  glGenTextures(1, &g.shadow_tex);
  glBindTexture(GL_TEXTURE_2D, g.shadow_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, options_.shadow_size, options_.shadow_size, 0, GL_DEPTH_COMPONENT, GL_FLOAT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glGenFramebuffers(1, &g.shadow_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, g.shadow_tex, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);

  g.mesh_prog = program(kMeshVS, (std::string(kMeshFSHead) + kShadowGlsl + kMeshFS).c_str());
  g.depth_prog = program(kDepthVS, kDepthFS);
  g.sky_prog = program(kSkyVS, kSkyFS);
  g.line_prog = program(kLineVS, kLineFS);
  g.mesh_view_proj = glGetUniformLocation(g.mesh_prog, "u_view_proj");
  g.mesh_light_vp = glGetUniformLocation(g.mesh_prog, "u_light_vp");
  g.mesh_light_dir = glGetUniformLocation(g.mesh_prog, "u_light_dir");
  g.mesh_eye = glGetUniformLocation(g.mesh_prog, "u_eye");
  g.mesh_shadows = glGetUniformLocation(g.mesh_prog, "u_shadows");
  g.mesh_shadow_map = glGetUniformLocation(g.mesh_prog, "u_shadow_map");
  g.depth_light_vp = glGetUniformLocation(g.depth_prog, "u_light_vp");
  g.sky_inv_view_proj = glGetUniformLocation(g.sky_prog, "u_inv_view_proj");
  g.line_view_proj = glGetUniformLocation(g.line_prog, "u_view_proj");
  g.line_color = glGetUniformLocation(g.line_prog, "u_color");
  for (int shadowed = 0; shadowed < 2; ++shadowed) {
    Gpu::GroundProgram& gp = g.ground[shadowed];
    const std::string header = std::string("#version 330 core\n#define SHADOWED ") + (shadowed ? "1" : "0") + "\n";
    gp.prog = program((header + kGroundVS).c_str(), (header + kGroundFSHead + kShadowGlsl + kGroundFS).c_str());
    gp.view_proj = glGetUniformLocation(gp.prog, "u_view_proj");
    gp.light_vp = glGetUniformLocation(gp.prog, "u_light_vp");
    gp.eye = glGetUniformLocation(gp.prog, "u_eye");
    gp.color = glGetUniformLocation(gp.prog, "u_color");
    gp.diffuse = glGetUniformLocation(gp.prog, "u_diffuse");
    gp.shadows = glGetUniformLocation(gp.prog, "u_shadows");
    gp.shadow_map = glGetUniformLocation(gp.prog, "u_shadow_map");
  }

  glGenVertexArrays(1, &g.empty_vao);
  glGenVertexArrays(1, &g.line_vao);
  glGenBuffers(1, &g.line_vbo);
  glBindVertexArray(g.line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glGenBuffers(1, &g.instance_vbo);
  glGenVertexArrays(1, &g.ground_vao);
  glGenBuffers(1, &g.ground_vbo);
  glBindVertexArray(g.ground_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.ground_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);

  g.body = load_mesh(mesh_dir + "/body.obj");
  g.arm = load_mesh(mesh_dir + "/arm.obj");
  g.motor = load_mesh(mesh_dir + "/motor.obj");
  g.prop = load_mesh(mesh_dir + "/propeller.obj");
  g.star = load_mesh(mesh_dir + "/star.obj");
  glBindVertexArray(0);
}

void Renderer::make_framebuffer() {
  Gpu& g = *gpu_;
  if (g.fbo) {
    glDeleteRenderbuffers(1, &g.color);
    glDeleteRenderbuffers(1, &g.depth);
    glDeleteFramebuffers(1, &g.fbo);
  }
  glGenFramebuffers(1, &g.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glGenRenderbuffers(1, &g.color);
  glBindRenderbuffer(GL_RENDERBUFFER, g.color);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, options_.width, options_.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g.color);
  glGenRenderbuffers(1, &g.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, options_.width, options_.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw std::runtime_error("incomplete framebuffer");
}

void Renderer::resize(int width, int height) {
  if (width == options_.width && height == options_.height) return;
  options_.width = width;
  options_.height = height;
  make_framebuffer();
}

Renderer::~Renderer() {
  Gpu& g = *gpu_;
  for (MeshGpu* m : {&g.body, &g.arm, &g.motor, &g.prop, &g.star}) {
    glDeleteBuffers(1, &m->vbo);
    glDeleteVertexArrays(1, &m->vao);
  }
  glDeleteBuffers(1, &g.instance_vbo);
  glDeleteBuffers(1, &g.line_vbo);
  glDeleteVertexArrays(1, &g.line_vao);
  glDeleteVertexArrays(1, &g.empty_vao);
  glDeleteBuffers(1, &g.ground_vbo);
  glDeleteVertexArrays(1, &g.ground_vao);
  for (GLuint p : {g.mesh_prog, g.depth_prog, g.sky_prog, g.line_prog, g.ground[0].prog, g.ground[1].prog}) glDeleteProgram(p);
  glDeleteTextures(1, &g.shadow_tex);
  glDeleteFramebuffers(1, &g.shadow_fbo);
  glDeleteRenderbuffers(1, &g.color);
  glDeleteRenderbuffers(1, &g.depth);
  glDeleteFramebuffers(1, &g.fbo);
}

namespace {

/// Points a mesh's VAO at `count` instances starting at instance `first` of the bound buffer.
void bind_instances(const MeshGpu& mesh, GLuint buffer, std::size_t first) {
  glBindVertexArray(mesh.vao);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  const auto stride = static_cast<GLsizei>(sizeof(Instance));
  const std::size_t base = first * sizeof(Instance);
  for (GLuint c = 0; c < 4; ++c) {
    glVertexAttribPointer(2 + c, 4, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(base + c * 4 * sizeof(float)));
    glVertexAttribDivisor(2 + c, 1);
    glEnableVertexAttribArray(2 + c);
  }
  glVertexAttribPointer(6, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(base + 16 * sizeof(float)));
  glVertexAttribDivisor(6, 1);
  glEnableVertexAttribArray(6);
  glVertexAttribPointer(7, 1, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(base + 19 * sizeof(float)));
  glVertexAttribDivisor(7, 1);
  glEnableVertexAttribArray(7);
}

/// The ground square [-kGroundHalf, kGroundHalf]^2 at z = 0 split into the rectangle `inner`
/// (x0, y0, x1, y1; the shadow footprint, drawn shadowed) and the ring around it (drawn without
/// the shadow lookup): 2 + 8 triangles, vertices shared along every edge, so the two parts meet
/// without a crack or an overlap. Returns the vertex count of the inner part (first in `out`).
constexpr float kGroundHalf = 200.0f;  ///< m: the ground's half width

int ground_geometry(const Eigen::Vector4f& inner, std::vector<float>& out) {
  out.clear();
  const float h = kGroundHalf;
  const Eigen::Vector2f o[4] = {{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  const Eigen::Vector2f i[4] = {{inner[0], inner[1]}, {inner[2], inner[1]}, {inner[2], inner[3]}, {inner[0], inner[3]}};
  const auto tri = [&](const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c) {
    out.insert(out.end(), {a.x(), a.y(), 0.0f, b.x(), b.y(), 0.0f, c.x(), c.y(), 0.0f});
  };
  const bool has_inner = inner[2] > inner[0] && inner[3] > inner[1];
  if (!has_inner) {
    tri(o[0], o[1], o[2]);
    tri(o[0], o[2], o[3]);
    return 0;
  }
  tri(i[0], i[1], i[2]);
  tri(i[0], i[2], i[3]);
  for (int k = 0; k < 4; ++k) {  // the trapezoid between outer edge k and inner edge k
    const int n = (k + 1) % 4;
    tri(o[k], o[n], i[n]);
    tri(o[k], i[n], i[k]);
  }
  return 6;
}

}  // namespace

void Renderer::draw(const Snapshot& snap, const Camera& camera, const CameraDesc& look) {
  Gpu& g = *gpu_;
  const Vec3 eye = camera.eye().cast<float>();
  const Mat4 view_proj = (camera.projection() * camera.view()).cast<float>();

  // Light: a sun from above, its orthographic view covering every drone and target.
  Vec3 lo = Vec3::Constant(1e9f), hi = Vec3::Constant(-1e9f);
  for (const DroneSnapshot& d : snap.drones) {
    for (const Eigen::Vector3d& p : {d.p_W, d.target}) {
      lo = lo.cwiseMin(p.cast<float>());
      hi = hi.cwiseMax(p.cast<float>());
    }
  }
  lo.z() = std::min(lo.z(), 0.0f);
  const Vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * (hi - lo).norm() + 1.0f;
  const Vec3 light_dir = Vec3(-0.25f, -0.18f, -1.0f).normalized();
  const Mat4 light_vp = ortho(radius, 0.1f, 4.0f * radius + 20.0f) *
                        look_at((centre - light_dir * (2.0f * radius + 10.0f)).cast<double>(), centre.cast<double>(),
                                Eigen::Vector3d::UnitY())
                            .cast<float>();

  const Eigen::Vector3d forward = (camera.target() - camera.eye()).normalized();
  const double focal_px = 0.5 * options_.height / std::tan(camera.fov_deg() * M_PI / 360.0);

  // Instances grouped by mesh: [body][arm][motor][prop] cast shadows, then [star] (markers) and
  // the motors and propellers too small in the shadow map to cast a visible shadow.
  enum Group { kBody, kArm, kMotor, kProp, kStar, kMotorUnshadowed, kPropUnshadowed, kGroups };
  const double shadow_texels_per_m = options_.shadow_size / (2.0 * radius);
  std::vector<Instance> groups[kGroups];
  const std::size_t n = snap.drones.size();
  groups[kBody].reserve(n);
  for (int k : {kArm, kMotor, kProp}) groups[k].reserve(4 * n);
  for (const DroneSnapshot& d : snap.drones) {
    const Eigen::Matrix3f R = d.q_WB.toRotationMatrix().cast<float>();
    const Vec3 p = d.p_W.cast<float>();
    const float L = static_cast<float>(d.arm_length);
    // A crashed drone is drawn dark, so it stands out in a swarm.
    const Vec3 color = d.crashed ? Vec3(0.15f, 0.15f, 0.15f) : Vec3(d.color.cast<float>());
    groups[kBody].push_back(instance(transform(R, p, Vec3::Constant(L)), color, 0.0f));
    // Level of detail: a drone whose arm spans under kDetailPixels on screen is drawn as hub
    // and arms only (its motors and propellers would be sub-pixel); swarms stay cheap to watch.
    const double depth = std::max(Camera::kNear, (d.p_W - camera.eye()).dot(forward));
    const bool detailed = d.arm_length * focal_px / depth >= kDetailPixels;
    // The same in the shadow map: a propeller spanning less than the PCF kernel (3 texels) leaves
    // no shape in the shadow, so its motors and propellers are left out of the shadow pass.
    const bool shadow_detailed = d.prop_radius * shadow_texels_per_m >= kShadowDetailTexels;
    const int motor_group = shadow_detailed ? kMotor : kMotorUnshadowed, prop_group = shadow_detailed ? kProp : kPropUnshadowed;
    for (int r = 0; r < 4; ++r) {
      const Vec3 rp = d.rotor_positions.col(r).cast<float>();
      const float yaw = std::atan2(rp.y(), rp.x());
      const float len = rp.head<2>().norm();
      const Eigen::Matrix3f Rz = Eigen::AngleAxisf(yaw, Vec3::UnitZ()).toRotationMatrix();
      groups[kArm].push_back(instance(transform(R * Rz, p, Vec3(len, L, L)), Vec3(0.18f, 0.18f, 0.2f), 0.0f));
      if (!detailed) continue;
      const Vec3 pod = p + R * rp;
      groups[motor_group].push_back(instance(transform(R, pod, Vec3::Constant(L)), Vec3(0.55f, 0.56f, 0.6f), 0.0f));
      const float angle = static_cast<float>(std::fmod(d.rotor_angles[r], 2.0 * M_PI));
      const Eigen::Matrix3f Rp = R * Eigen::AngleAxisf(angle, Vec3::UnitZ()).toRotationMatrix();
      const float pr = static_cast<float>(d.prop_radius);
      const Vec3 prop_colour = d.spins[r] > 0 ? Vec3(0.08f, 0.08f, 0.1f) : Vec3(0.85f, 0.85f, 0.88f);
      groups[prop_group].push_back(instance(transform(Rp, pod + R * Vec3(0, 0, 0.1f * L), Vec3(pr, pr, pr)), prop_colour, 0.0f));
    }
    if (look.targets) {
      // The star stands upright and turns to face the camera; waypoints get smaller ones.
      const float size = std::max(0.06f, 0.45f * L);
      const auto star = [&](const Eigen::Vector3d& at, float scale, const Vec3& c) {
        const Vec3 tp = at.cast<float>();
        const float face = std::atan2(eye.y() - tp.y(), eye.x() - tp.x()) + static_cast<float>(M_PI / 2);
        groups[kStar].push_back(instance(
            transform(Eigen::AngleAxisf(face, Vec3::UnitZ()).toRotationMatrix(), tp, Vec3::Constant(scale * size)), c, 0.55f));
      };
      star(d.target, d.selected ? 1.3f : 1.0f, d.selected ? Vec3(1.0f, 0.85f, 0.1f) : Vec3(1.0f, 0.55f, 0.05f));
      for (const Eigen::Vector3d& w : d.waypoints) star(w, 0.6f, Vec3(1.0f, 0.7f, 0.3f));
    }
  }
  const MeshGpu* meshes[kGroups] = {&g.body, &g.arm, &g.motor, &g.prop, &g.star, &g.motor, &g.prop};
  // One buffer for every instance, plus the ground's identity instance at the end.
  std::size_t offsets[kGroups + 1];
  std::vector<Instance> all;
  all.reserve(5 * n + 16);
  for (int k = 0; k < kGroups; ++k) {
    offsets[k] = all.size();
    all.insert(all.end(), groups[k].begin(), groups[k].end());
  }
  offsets[kGroups] = all.size();
  glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(Instance)), all.data(), GL_STREAM_DRAW);
  const auto draw_group = [&](int k) {
    if (groups[k].empty()) return;
    bind_instances(*meshes[k], g.instance_vbo, offsets[k]);
    glDrawArraysInstanced(GL_TRIANGLES, 0, meshes[k]->count, static_cast<GLsizei>(groups[k].size()));
  };

  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);

  // Shadow pass: markers cast no shadow.
  // Profiling: DRONESIM_SKIP_PASSES with s (shadow map), g (ground), d (drones) leaves them out.
  static const char* skip = std::getenv("DRONESIM_SKIP_PASSES") ? std::getenv("DRONESIM_SKIP_PASSES") : "";
  if (look.shadows && !strchr(skip, 's')) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glViewport(0, 0, options_.shadow_size, options_.shadow_size);
    glClear(GL_DEPTH_BUFFER_BIT);
    glUseProgram(g.depth_prog);
    glUniformMatrix4fv(g.depth_light_vp, 1, GL_FALSE, light_vp.data());
    for (int k : {kBody, kArm, kMotor, kProp}) draw_group(k);
  }

  // Main pass.
  glBindFramebuffer(GL_FRAMEBUFFER, g.fbo);
  glViewport(0, 0, options_.width, options_.height);
  glClearColor(0.8f, 0.86f, 0.92f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.shadow_tex);

  if (snap.ground && !strchr(skip, 'g')) {
    // The drones' shadow footprint on z = 0: each drone's bounding sphere carried down the light
    // direction, widened by the ellipse's stretch 1 / |l_z| and by the PCF kernel's reach (two
    // shadow-map texels) plus a margin. Outside it the shadow map holds only the cleared depth,
    // so the lookup would return 1 exactly: the cheap variant draws the same pixels.
    Eigen::Vector4f inner(1.0f, 1.0f, -1.0f, -1.0f);  // empty
    if (look.shadows && n > 0) {
      const float reach = 3.0f * 2.0f * radius / static_cast<float>(options_.shadow_size) + 0.05f;
      Eigen::Vector2f lo2 = Eigen::Vector2f::Constant(1e9f), hi2 = Eigen::Vector2f::Constant(-1e9f);
      for (const DroneSnapshot& d : snap.drones) {
        const Vec3 p = d.p_W.cast<float>();
        const float r = static_cast<float>(1.5 * d.arm_length + d.prop_radius) / std::abs(light_dir.z()) + reach;
        const Eigen::Vector2f c = p.head<2>() + light_dir.head<2>() * (p.z() / -light_dir.z());
        lo2 = lo2.cwiseMin(c - Eigen::Vector2f::Constant(r));
        hi2 = hi2.cwiseMax(c + Eigen::Vector2f::Constant(r));
      }
      const float edge = kGroundHalf - 1e-3f;
      inner << std::clamp(lo2.x(), -edge, edge), std::clamp(lo2.y(), -edge, edge), std::clamp(hi2.x(), -edge, edge),
          std::clamp(hi2.y(), -edge, edge);
    }
    std::vector<float>& verts = ground_scratch_;
    const int inner_count = ground_geometry(inner, verts);
    glBindVertexArray(g.ground_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(float)), verts.data(), GL_STREAM_DRAW);
    const float diffuse = std::max(-light_dir.z(), 0.0f);
    const Vec3 ground_colour(0.62f, 0.68f, 0.6f);
    for (int shadowed = 0; shadowed < 2; ++shadowed) {
      const Gpu::GroundProgram& gp = g.ground[shadowed];
      const GLint first = shadowed ? 0 : inner_count;
      const GLsizei count = shadowed ? inner_count : static_cast<GLsizei>(verts.size() / 3) - inner_count;
      if (count == 0) continue;
      glUseProgram(gp.prog);
      glUniformMatrix4fv(gp.view_proj, 1, GL_FALSE, view_proj.data());
      glUniformMatrix4fv(gp.light_vp, 1, GL_FALSE, light_vp.data());
      glUniform3fv(gp.eye, 1, eye.data());
      glUniform3fv(gp.color, 1, ground_colour.data());
      glUniform1f(gp.diffuse, diffuse);
      glUniform1i(gp.shadows, 1);
      glUniform1i(gp.shadow_map, 0);
      glDrawArrays(GL_TRIANGLES, first, count);
    }
  }

  glUseProgram(g.mesh_prog);
  glUniformMatrix4fv(g.mesh_view_proj, 1, GL_FALSE, view_proj.data());
  glUniformMatrix4fv(g.mesh_light_vp, 1, GL_FALSE, light_vp.data());
  glUniform3fv(g.mesh_light_dir, 1, light_dir.data());
  glUniform3fv(g.mesh_eye, 1, eye.data());
  glUniform1i(g.mesh_shadows, look.shadows ? 1 : 0);
  glUniform1i(g.mesh_shadow_map, 0);
  if (!strchr(skip, 'd')) for (int k = 0; k < kGroups; ++k) draw_group(k);

  // The sky last, behind everything: its fragments run only where the depth buffer is empty.
  glUseProgram(g.sky_prog);
  const Mat4 inv = view_proj.inverse();
  glUniformMatrix4fv(g.sky_inv_view_proj, 1, GL_FALSE, inv.data());
  glDepthFunc(GL_LEQUAL);
  glDepthMask(GL_FALSE);
  glBindVertexArray(g.empty_vao);
  glDrawArrays(GL_TRIANGLES, 0, 3);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);

  // Trails, waypoint paths and the wind arrow.
  glUseProgram(g.line_prog);
  glUniformMatrix4fv(g.line_view_proj, 1, GL_FALSE, view_proj.data());
  glBindVertexArray(g.line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
  const auto draw_lines = [&](const std::vector<float>& pts, GLenum mode, const Vec3& color) {
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(pts.size() * sizeof(float)), pts.data(), GL_STREAM_DRAW);
    glUniform3fv(g.line_color, 1, color.data());
    glDrawArrays(mode, 0, static_cast<GLsizei>(pts.size() / 3));
  };
  if (look.trails) {
    for (std::size_t i = 0; i < snap.trails.size() && i < n; ++i) {
      if (snap.trails[i].size() < 2) continue;
      std::vector<float> pts;
      for (const Vec3& p : snap.trails[i]) pts.insert(pts.end(), {p.x(), p.y(), p.z()});
      draw_lines(pts, GL_LINE_STRIP, snap.drones[i].color.cast<float>() * 0.8f);
    }
  }
  if (look.targets) {
    for (const DroneSnapshot& d : snap.drones) {
      if (d.waypoints.empty()) continue;
      std::vector<float> pts{static_cast<float>(d.target.x()), static_cast<float>(d.target.y()),
                             static_cast<float>(d.target.z())};
      for (const Eigen::Vector3d& w : d.waypoints) {
        pts.insert(pts.end(), {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())});
      }
      draw_lines(pts, GL_LINE_STRIP, Vec3(1.0f, 0.6f, 0.2f));
    }
  }
  const Vec3 wind = snap.wind.cast<float>();
  if (look.wind_arrow && wind.norm() > 1e-3f) {
    // From the look-at point, 0.3 m per m/s, with a two-line head.
    const Vec3 a = camera.target().cast<float>() + Vec3(0, 0, 0.8f), b = a + 0.3f * wind;
    const Vec3 back = -(b - a).normalized() * 0.2f;
    const Vec3 side = (b - a).normalized().cross(Vec3::UnitZ()) * 0.1f;
    draw_lines({a.x(), a.y(), a.z(), b.x(), b.y(), b.z(), b.x(), b.y(), b.z(), b.x() + back.x() + side.x(),
                b.y() + back.y() + side.y(), b.z() + back.z(), b.x(), b.y(), b.z(), b.x() + back.x() - side.x(),
                b.y() + back.y() - side.y(), b.z() + back.z()},
               GL_LINES, Vec3(0.1f, 0.3f, 0.8f));
  }
  glBindVertexArray(0);
}

Image Renderer::read_back() const {
  // Bottom row first in GL, so flip.
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->fbo);
  Image img(options_.width, options_.height);
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(options_.width) * options_.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, options_.width, options_.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  for (int y = 0; y < options_.height; ++y) {
    const std::uint8_t* src = &raw[static_cast<std::size_t>(options_.height - 1 - y) * options_.width * 4];
    std::uint8_t* dst = img.at(0, y);
    for (int x = 0; x < options_.width; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return img;
}

void Renderer::bind_framebuffer() const {
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->fbo);
  glViewport(0, 0, options_.width, options_.height);
}

void Renderer::blit_to_window(int width, int height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, gpu_->fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  // Scaled (the window's render scale), bilinear; at the same size, an exact copy.
  const bool same = width == options_.width && height == options_.height;
  glBlitFramebuffer(0, 0, options_.width, options_.height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, same ? GL_NEAREST : GL_LINEAR);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

Image Renderer::render(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look) {
  draw(snapshot, camera, look);
  return read_back();
}

Image Renderer::render(const World& world, const CameraDesc& look) {
  Snapshot snap = take_snapshot(world);
  trails_.record(snap, look.trail_seconds);
  return render(snap, Camera::from_scene(look, snap, world.scene(), options_.width, options_.height), look);
}

}  // namespace dronesim
