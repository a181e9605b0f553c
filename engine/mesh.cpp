#include "engine/mesh.hpp"

#include <cmath>
#include <stdexcept>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

namespace dronesim {
namespace {

void tri(TriangleMesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
  for (const Eigen::Vector3f* v : {&a, &b, &c}) m.vertices.insert(m.vertices.end(), {v->x(), v->y(), v->z()});
}

void quad(TriangleMesh& m, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, const Eigen::Vector3f& d) {
  tri(m, a, b, c);
  tri(m, a, c, d);
}

}  // namespace

Eigen::AlignedBox3f TriangleMesh::bounds() const {
  Eigen::AlignedBox3f box;
  for (std::size_t i = 0; i + 2 < vertices.size(); i += 3) box.extend(Eigen::Vector3f(vertices[i], vertices[i + 1], vertices[i + 2]));
  return box;
}

TriangleMesh load_triangle_mesh(const std::string& path, double scale) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices);
  if (!scene || !scene->mNumMeshes) {
    const std::string why = importer.GetErrorString();
    throw std::runtime_error("cannot load mesh " + path + ": " + (why.empty() ? "it holds no meshes" : why));
  }
  TriangleMesh out;
  out.file = path;
  const auto s = static_cast<float>(scale);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulation
      for (unsigned k = 0; k < 3; ++k) {
        const aiVector3D& v = mesh->mVertices[face.mIndices[k]];
        out.vertices.insert(out.vertices.end(), {s * v.x, s * v.y, s * v.z});
      }
    }
  }
  if (out.vertices.empty()) throw std::runtime_error("cannot load mesh " + path + ": it holds no triangles");
  for (const float v : out.vertices) {
    if (!std::isfinite(v)) throw std::runtime_error("cannot load mesh " + path + ": a vertex is not finite");
  }
  return out;
}

TriangleMesh unit_box() {
  TriangleMesh m;
  const auto p = [](int i, int j, int k) { return Eigen::Vector3f(i ? 0.5f : -0.5f, j ? 0.5f : -0.5f, k ? 0.5f : -0.5f); };
  quad(m, p(0, 0, 0), p(0, 1, 0), p(1, 1, 0), p(1, 0, 0));  // bottom
  quad(m, p(0, 0, 1), p(1, 0, 1), p(1, 1, 1), p(0, 1, 1));  // top
  quad(m, p(0, 0, 0), p(1, 0, 0), p(1, 0, 1), p(0, 0, 1));
  quad(m, p(1, 0, 0), p(1, 1, 0), p(1, 1, 1), p(1, 0, 1));
  quad(m, p(1, 1, 0), p(0, 1, 0), p(0, 1, 1), p(1, 1, 1));
  quad(m, p(0, 1, 0), p(0, 0, 0), p(0, 0, 1), p(0, 1, 1));
  return m;
}

TriangleMesh unit_cylinder(int sides) {
  TriangleMesh m;
  const Eigen::Vector3f top(0, 0, 0.5f), bottom(0, 0, -0.5f);
  for (int k = 0; k < sides; ++k) {
    const float a0 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k) / static_cast<float>(sides);
    const float a1 = 2.0f * static_cast<float>(M_PI) * static_cast<float>(k + 1) / static_cast<float>(sides);
    const Eigen::Vector3f r0(std::cos(a0), std::sin(a0), 0.0f), r1(std::cos(a1), std::sin(a1), 0.0f);
    quad(m, r0 + bottom, r1 + bottom, r1 + top, r0 + top);
    tri(m, top, r0 + top, r1 + top);
    tri(m, bottom, r1 + bottom, r0 + bottom);
  }
  return m;
}

TriangleMesh unit_sphere(int rings, int segments) {
  TriangleMesh m;
  const auto at = [&](int i, int j) {
    const float th = static_cast<float>(M_PI) * static_cast<float>(i) / static_cast<float>(rings);
    const float ph = 2.0f * static_cast<float>(M_PI) * static_cast<float>(j) / static_cast<float>(segments);
    return Eigen::Vector3f(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      if (i > 0) tri(m, at(i, j), at(i + 1, j), at(i, j + 1));
      if (i + 1 < rings) tri(m, at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
    }
  }
  return m;
}

}  // namespace dronesim
