#include "render/renderer.hpp"
#include "render/render_list.hpp"
#include "render/shaders.hpp"

#include <epoxy/gl.h>

#include "config/assets.hpp"
#include "engine/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>

namespace dronesim {
namespace {

using Mat4 = Eigen::Matrix4f;
using Vec3 = Eigen::Vector3f;
using namespace shaders;

/// Throws with the info log when a shader did not compile or a program did not link.
template <typename GetIv, typename GetLog>
void check_gl_object(GLuint object, GLenum status, GetIv get_iv, GetLog get_log, const char* what) {
  GLint ok = 0;
  get_iv(object, status, &ok);
  if (ok) return;
  char log[2048];
  get_log(object, static_cast<GLsizei>(sizeof log), nullptr, log);
  throw std::runtime_error(std::string(what) + ": " + log);
}

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  check_gl_object(s, GL_COMPILE_STATUS, glGetShaderiv, glGetShaderInfoLog, "shader compile error");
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
  check_gl_object(p, GL_LINK_STATUS, glGetProgramiv, glGetProgramInfoLog, "shader link error");
  return p;
}

struct MeshGpu {
  GLuint vao = 0, vbo = 0, ebo = 0;
  GLsizei count = 0;  ///< indices
};

/// A triangle mesh indexed: each distinct position once, the triangles as three indices each (the
/// order of the triangles and of their corners kept, so their winding is too).
struct IndexedMesh {
  std::vector<float> positions;
  std::vector<std::uint32_t> indices;
};

IndexedMesh shared_vertices(const TriangleMesh& mesh) {
  IndexedMesh out;
  std::map<std::array<float, 3>, std::uint32_t> index;
  const std::vector<float>& v = mesh.vertices;
  out.indices.reserve(v.size() / 3);
  for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
    const std::array<float, 3> p{v[i], v[i + 1], v[i + 2]};
    const auto [at, added] = index.try_emplace(p, static_cast<std::uint32_t>(out.positions.size() / 3));
    if (added) out.positions.insert(out.positions.end(), p.begin(), p.end());
    out.indices.push_back(at->second);
  }
  return out;
}

/// Uploads a mesh as shared positions (location 0) and an index buffer (the VAO keeps both).
MeshGpu upload_mesh(const TriangleMesh& mesh) {
  const IndexedMesh m = shared_vertices(mesh);
  MeshGpu g;
  g.count = static_cast<GLsizei>(m.indices.size());
  glGenVertexArrays(1, &g.vao);
  glGenBuffers(1, &g.vbo);
  glGenBuffers(1, &g.ebo);
  glBindVertexArray(g.vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.positions.size() * sizeof(float)), m.positions.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(m.indices.size() * sizeof(std::uint32_t)), m.indices.data(),
               GL_STATIC_DRAW);
  return g;
}

MeshGpu load_mesh(const std::string& path) { return upload_mesh(load_triangle_mesh(path)); }

}  // namespace

struct Renderer::Gpu {
  GLuint fbo = 0, color = 0, depth = 0;
  GLuint shadow_fbo = 0, shadow_tex = 0;
  GLuint mesh_prog = 0, depth_prog = 0, far_prog = 0, sky_prog = 0, line_prog = 0;
  GLuint empty_vao = 0, line_vao = 0, line_vbo = 0, instance_vbo = 0, ground_vao = 0, ground_vbo = 0;
  MeshGpu body, arm, motor, prop, star, body_lo, motor_lo, prop_lo, box, cylinder, sphere;
  std::map<std::shared_ptr<const TriangleMesh>, MeshGpu> own_meshes;  ///< obstacles' meshes, uploaded once
  // Uniform locations, looked up once.
  GLint mesh_view_proj = -1, mesh_light_vp = -1, mesh_light_dir = -1, mesh_eye = -1, mesh_shadows = -1, mesh_shadow_map = -1;
  /// The ground's two variants: [0] without shadows, [1] with the PCF lookup.
  struct GroundProgram {
    GLuint prog = 0;
    GLint view_proj = -1, light_vp = -1, eye = -1, color = -1, diffuse = -1, shadows = -1, shadow_map = -1;
  } ground[2];
  GLint depth_light_vp = -1, sky_inv_view_proj = -1, line_view_proj = -1, line_color = -1;
};

std::string default_mesh_dir() { return find_asset("meshes", ""); }

Renderer::Renderer(const RenderOptions& options, const std::string& mesh_dir) : options_(options), gpu_(std::make_unique<Gpu>()) {
  Gpu& g = *gpu_;
  make_framebuffer();

  glGenTextures(1, &g.shadow_tex);
  glBindTexture(GL_TEXTURE_2D, g.shadow_tex);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, options_.shadow_size, options_.shadow_size, 0, GL_DEPTH_COMPONENT, GL_FLOAT,
               nullptr);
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
  g.far_prog = program(kFarVS, kDepthFS);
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
  g.body_lo = load_mesh(mesh_dir + "/body_lo.obj");
  g.motor_lo = load_mesh(mesh_dir + "/motor_lo.obj");
  g.prop_lo = load_mesh(mesh_dir + "/propeller_lo.obj");
  g.box = upload_mesh(unit_box());
  g.cylinder = upload_mesh(unit_cylinder());
  g.sphere = upload_mesh(unit_sphere());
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
  for (auto& [mesh, gpu] : g.own_meshes) {
    glDeleteBuffers(1, &gpu.vbo);
    glDeleteBuffers(1, &gpu.ebo);
    glDeleteVertexArrays(1, &gpu.vao);
  }
  for (MeshGpu* m : {&g.body, &g.arm, &g.motor, &g.prop, &g.star, &g.body_lo, &g.motor_lo, &g.prop_lo, &g.box, &g.cylinder, &g.sphere}) {
    glDeleteBuffers(1, &m->vbo);
    glDeleteBuffers(1, &m->ebo);
    glDeleteVertexArrays(1, &m->vao);
  }
  glDeleteBuffers(1, &g.instance_vbo);
  glDeleteBuffers(1, &g.line_vbo);
  glDeleteVertexArrays(1, &g.line_vao);
  glDeleteVertexArrays(1, &g.empty_vao);
  glDeleteBuffers(1, &g.ground_vbo);
  glDeleteVertexArrays(1, &g.ground_vao);
  for (GLuint p : {g.mesh_prog, g.depth_prog, g.far_prog, g.sky_prog, g.line_prog, g.ground[0].prog, g.ground[1].prog}) glDeleteProgram(p);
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

/// The ground at z = 0: the square [-kGroundHalf, kGroundHalf]^2 (drawn without the shadow
/// lookup), then the shadow footprints (drawn over it with the lookup), two triangles each.
/// Returns the vertex count of the square (first in `out`).
int ground_geometry(const std::vector<Eigen::Vector4f>& footprints, std::vector<float>& out) {
  out.clear();
  out.reserve(18 * (footprints.size() + 1));
  const auto rect = [&](float x0, float y0, float x1, float y1) {
    out.insert(out.end(), {x0, y0, 0.0f, x1, y0, 0.0f, x1, y1, 0.0f, x0, y0, 0.0f, x1, y1, 0.0f, x0, y1, 0.0f});
  };
  rect(-kGroundHalf, -kGroundHalf, kGroundHalf, kGroundHalf);
  for (const Eigen::Vector4f& f : footprints) rect(f[0], f[1], f[2], f[3]);
  return 6;
}

}  // namespace

RenderList Renderer::render_list(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look) const {
  return build_render_list(snapshot, camera, look, RenderListOptions{options_.height, options_.shadow_size});
}

void Renderer::draw(const Snapshot& snapshot, const Camera& camera, const CameraDesc& look) { draw(render_list(snapshot, camera, look)); }

void Renderer::draw(const RenderList& list, bool shadow_map_drawn) {
  draw_passes(list, gpu_->fbo, options_.width, options_.height, shadow_map_drawn ? kViewPass : kAllPasses);
}

void Renderer::draw_to_window(const RenderList& list, int width, int height, bool shadow_map_drawn) {
  draw_passes(list, 0, width, height, shadow_map_drawn ? kViewPass : kAllPasses);
}

void Renderer::draw_shadow_map(const RenderList& list) {
  draw_passes(list, gpu_->fbo, options_.width, options_.height, kShadowMapPass);
  glFlush();  // (llvmpipe starts rasterising it now)
}

void Renderer::draw_passes(const RenderList& list, unsigned target, int width, int height, int passes) {
  Gpu& g = *gpu_;
  const auto& groups = list.groups;
  const Vec3& eye = list.eye;
  const Mat4& view_proj = list.view_proj;
  const Vec3& light_dir = list.light_dir;
  const Mat4& light_vp = list.light_vp;
  const std::size_t n = groups[kBody].size();

  const MeshGpu* meshes[kRenderGroups] = {&g.body,    &g.arm,  &g.motor, &g.prop,     &g.body_lo, &g.motor_lo,
                                          &g.prop_lo, &g.star, &g.box,   &g.cylinder, &g.sphere};
  // One buffer for every instance: the view's groups, the shadow map's, then the own meshes'.
  // Uploaded by the shadow map's pass (a view's pass after one for the same list finds them there).
  const bool upload = passes & kShadowMapPass;
  std::size_t offsets[2][kRenderGroups];
  std::size_t own_offset = 0;
  std::vector<Instance> all;
  if (upload) all.reserve(10 * n + 32 + list.meshes.size());
  for (int pass = 0; pass < 2; ++pass) {
    for (int k = 0; k < kRenderGroups; ++k) {
      offsets[pass][k] = own_offset;
      const std::vector<Instance>& group = pass ? list.shadow_groups[k] : groups[k];
      if (upload) all.insert(all.end(), group.begin(), group.end());
      own_offset += group.size();
    }
  }
  if (upload) {
    for (const MeshInstance& m : list.meshes) {
      all.push_back(m.instance);
      if (!g.own_meshes.count(m.mesh)) g.own_meshes.emplace(m.mesh, upload_mesh(*m.mesh));
    }
    glBindBuffer(GL_ARRAY_BUFFER, g.instance_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(Instance)), all.data(), GL_STREAM_DRAW);
  }
  // The drones' parts are closed (or, the arms, closed where they are seen) and wound outward
  // (tested): their back faces are always hidden behind their front faces, in the view and from
  // the light, so they are culled, half the triangles off the rasteriser. The stars (wound inward)
  // and the obstacles' meshes (from files or assimp, wound as they come) are drawn two-sided.
  const auto draw_group = [&](int k, bool shadow_pass) {
    const std::size_t count = (shadow_pass ? list.shadow_groups[k] : groups[k]).size();
    if (count == 0) return;
    if (k != kStar && k < kObstacleBox) glEnable(GL_CULL_FACE);
    bind_instances(*meshes[k], g.instance_vbo, offsets[shadow_pass ? 1 : 0][k]);
    glDrawElementsInstanced(GL_TRIANGLES, meshes[k]->count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(count));
    glDisable(GL_CULL_FACE);
  };
  const auto draw_own_meshes = [&] {
    for (std::size_t k = 0; k < list.meshes.size(); ++k) {
      const MeshGpu& mesh = g.own_meshes.at(list.meshes[k].mesh);
      bind_instances(mesh, g.instance_vbo, own_offset + k);
      glDrawElementsInstanced(GL_TRIANGLES, mesh.count, GL_UNSIGNED_INT, nullptr, 1);
    }
  };

  glEnable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);

  // Shadow pass: markers cast no shadow.
  // Profiling: DRONESIM_SKIP_PASSES with s (shadow map), g (ground), d (drones), k (sky), l (lines) leaves them out.
  static const char* skip = std::getenv("DRONESIM_SKIP_PASSES") ? std::getenv("DRONESIM_SKIP_PASSES") : "";
  if ((passes & kShadowMapPass) && list.shadows && !strchr(skip, 's')) {
    glBindFramebuffer(GL_FRAMEBUFFER, g.shadow_fbo);
    glViewport(0, 0, options_.shadow_size, options_.shadow_size);
    // Only the parts the passes read are cleared, and drawing stays within their bounding region:
    // software GL walks every texel it is given, and a glClear with a scissor is drawn as a quad
    // over the whole rectangle on llvmpipe (for a few drones the parts are a small part of it).
    // The parts are set to the far depth by quads drawn in one go.
    const float size = static_cast<float>(options_.shadow_size);
    const Eigen::Vector4f& r = list.shadow_region;
    const int x0 = std::max(0, static_cast<int>(std::floor((r[0] + 1.0f) * 0.5f * size)));
    const int y0 = std::max(0, static_cast<int>(std::floor((r[1] + 1.0f) * 0.5f * size)));
    const int x1 = std::min(options_.shadow_size, static_cast<int>(std::ceil((r[2] + 1.0f) * 0.5f * size)));
    const int y1 = std::min(options_.shadow_size, static_cast<int>(std::ceil((r[3] + 1.0f) * 0.5f * size)));
    glEnable(GL_SCISSOR_TEST);
    glScissor(x0, y0, std::max(0, x1 - x0), std::max(0, y1 - y0));
    std::vector<float>& quads = vertex_scratch_;
    quads.clear();
    for (const Eigen::Vector4f& q : list.shadow_parts) {
      quads.insert(quads.end(),
                   {q[0], q[1], 0.0f, q[2], q[1], 0.0f, q[2], q[3], 0.0f, q[0], q[1], 0.0f, q[2], q[3], 0.0f, q[0], q[3], 0.0f});
    }
    glUseProgram(g.far_prog);
    glDepthFunc(GL_ALWAYS);
    glBindVertexArray(g.line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(quads.size() * sizeof(float)), quads.data(), GL_STREAM_DRAW);
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(quads.size() / 3));
    glDepthFunc(GL_LESS);
    glUseProgram(g.depth_prog);
    glUniformMatrix4fv(g.depth_light_vp, 1, GL_FALSE, light_vp.data());
    for (int k = 0; k < kRenderGroups; ++k) draw_group(k, true);
    draw_own_meshes();
    glDisable(GL_SCISSOR_TEST);
  }

  if (!(passes & kViewPass)) return;

  // Main pass.
  glBindFramebuffer(GL_FRAMEBUFFER, target);
  glViewport(0, 0, width, height);
  glClearColor(list.clear_colour.x(), list.clear_colour.y(), list.clear_colour.z(), 1.0f);
  // Only what the passes do not overwrite is cleared: a clear is a pass over its pixels on software
  // GL (a scissored one is drawn as a quad on llvmpipe). With a sky, every pixel is written (the sky
  // fills wherever the depth buffer is still clear), so colour is not cleared; and the rows under
  // list.sky_from, which the ground covers from edge to edge, are not cleared at all: the ground is
  // drawn first, over whatever their depth holds (GL_ALWAYS), so the sky's rows alone need their
  // depth cleared. Into the window the scissor also keeps the clear off the panel's strip.
  const bool sky = list.sky && !strchr(skip, 'k');
  const bool ground = list.ground && !strchr(skip, 'g');
  // Rows from the bottom that the ground covers (a row's margin kept).
  const int covered = sky && ground ? std::max(0, static_cast<int>(std::floor(list.sky_from * static_cast<float>(height))) - 1) : 0;
  if (covered < height) {
    const bool scissor = target == 0 || covered > 0;
    if (scissor) {
      glEnable(GL_SCISSOR_TEST);
      glScissor(0, covered, width, height - covered);
    }
    glClear(sky ? GL_DEPTH_BUFFER_BIT : GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    if (scissor) glDisable(GL_SCISSOR_TEST);
  }

  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, g.shadow_tex);
  if (list.shadows) {
    // A draw without pixels that samples the shadow map, first in the view's work. llvmpipe
    // (Mesa 22), at the first draw that samples a texture an earlier scene wrote, flushes the
    // work queued so far and waits for it to be shaded: at the first shadowed ground draw that
    // was the whole ground (3.2 ms of the click demo's frame at 1280x800, the main thread idle,
    // the panel not yet queued). Here the wait finds only the shadow map's scene, long shaded.
    glUseProgram(g.ground[1].prog);
    glUniform1i(g.ground[1].shadow_map, 0);
    glBindVertexArray(g.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);  // (every vertex at the origin: no area, no fragment)
  }

  if (ground) {
    std::vector<float>& verts = vertex_scratch_;
    const int square_count = ground_geometry(list.shadow_footprints, verts);
    glBindVertexArray(g.ground_vao);
    glBindBuffer(GL_ARRAY_BUFFER, g.ground_vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(float)), verts.data(), GL_STREAM_DRAW);
    const float diffuse = std::max(-light_dir.z(), 0.0f);
    const Vec3 ground_colour(0.62f, 0.68f, 0.6f);
    for (int shadowed = 0; shadowed < 2; ++shadowed) {
      const Gpu::GroundProgram& gp = g.ground[shadowed];
      const GLint first = shadowed ? square_count : 0;
      const GLsizei count = shadowed ? static_cast<GLsizei>(verts.size() / 3) - square_count : square_count;
      if (count == 0) continue;
      glUseProgram(gp.prog);
      glUniformMatrix4fv(gp.view_proj, 1, GL_FALSE, view_proj.data());
      glUniformMatrix4fv(gp.light_vp, 1, GL_FALSE, light_vp.data());
      glUniform3fv(gp.eye, 1, eye.data());
      glUniform3fv(gp.color, 1, ground_colour.data());
      glUniform1f(gp.diffuse, diffuse);
      glUniform1i(gp.shadows, 1);
      glUniform1i(gp.shadow_map, 0);
      // Nothing is drawn before the square: it is drawn whatever the depth buffer holds (in the
      // rows it covers, not cleared). The footprints lie on it: they replace its pixels whatever
      // the depth (their own triangles' depths differ from the square's in the last bits), and
      // leave its depth.
      glDepthFunc(GL_ALWAYS);
      if (shadowed) glDepthMask(GL_FALSE);
      glDrawArrays(GL_TRIANGLES, first, count);
      glDepthFunc(GL_LESS);
      glDepthMask(GL_TRUE);
    }
  }

  glUseProgram(g.mesh_prog);
  glUniformMatrix4fv(g.mesh_view_proj, 1, GL_FALSE, view_proj.data());
  glUniformMatrix4fv(g.mesh_light_vp, 1, GL_FALSE, light_vp.data());
  glUniform3fv(g.mesh_light_dir, 1, light_dir.data());
  glUniform3fv(g.mesh_eye, 1, eye.data());
  glUniform1i(g.mesh_shadows, list.shadows ? 1 : 0);
  glUniform1i(g.mesh_shadow_map, 0);
  if (!strchr(skip, 'd')) {
    for (int k = 0; k < kRenderGroups; ++k) draw_group(k, false);
    draw_own_meshes();
  }

  // The sky last, behind everything: its fragments run only where the depth buffer is empty.
  if (sky) {
    glUseProgram(g.sky_prog);
    const Mat4 inv = view_proj.inverse();
    glUniformMatrix4fv(g.sky_inv_view_proj, 1, GL_FALSE, inv.data());
    glDepthFunc(GL_LEQUAL);
    glDepthMask(GL_FALSE);
    // Only the rows above where the ground covers the view: below, every fragment would fail the
    // depth test, and software GL still walks each of their blocks (and their depth is not cleared).
    glEnable(GL_SCISSOR_TEST);
    glScissor(0, covered, width, height - covered);
    glBindVertexArray(g.empty_vao);
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glDisable(GL_SCISSOR_TEST);
    glDepthMask(GL_TRUE);
    glDepthFunc(GL_LESS);
  }

  // Trails, waypoint paths and the wind arrow.
  glUseProgram(g.line_prog);
  glUniformMatrix4fv(g.line_view_proj, 1, GL_FALSE, view_proj.data());
  glBindVertexArray(g.line_vao);
  glBindBuffer(GL_ARRAY_BUFFER, g.line_vbo);
  const std::vector<LineBatch> no_lines;
  for (const LineBatch& l : strchr(skip, 'l') ? no_lines : list.lines) {
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(l.points.size() * sizeof(float)), l.points.data(), GL_STREAM_DRAW);
    glUniform3fv(g.line_color, 1, l.colour.data());
    glDrawArrays(l.strip ? GL_LINE_STRIP : GL_LINES, 0, static_cast<GLsizei>(l.points.size() / 3));
  }
  glBindVertexArray(0);
}

Image Renderer::read_back() const {
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->fbo);
  std::vector<std::uint8_t> raw(static_cast<std::size_t>(options_.width) * options_.height * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, options_.width, options_.height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  return from_gl_rgba(raw.data(), options_.width, options_.height);
}

std::vector<float> Renderer::read_depth() const {
  glBindFramebuffer(GL_FRAMEBUFFER, gpu_->fbo);
  const auto w = static_cast<std::size_t>(options_.width), h = static_cast<std::size_t>(options_.height);
  std::vector<float> raw(w * h), out(w * h);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, options_.width, options_.height, GL_DEPTH_COMPONENT, GL_FLOAT, raw.data());
  for (std::size_t y = 0; y < h; ++y) std::copy_n(raw.data() + (h - 1 - y) * w, w, out.data() + y * w);
  return out;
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
