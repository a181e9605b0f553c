// Triangle meshes: loaded from a file through assimp (OBJ, STL, glTF, PLY and the rest it reads)
// or made for the primitive obstacle shapes. The same triangles go into Bullet (a static or
// kinematic btBvhTriangleMeshShape) and onto the screen, so what is drawn is what is hit.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace dronesim {

/// Triangles as three vertices each (x, y, z per vertex), in the mesh's own frame, m.
struct TriangleMesh {
  std::string file;             ///< where it came from ("" for a made one)
  std::vector<float> vertices;  ///< 9 floats per triangle
  std::size_t triangles() const { return vertices.size() / 9; }
  Eigen::AlignedBox3f bounds() const;
};

/// A model's visual mesh, loaded: drawn at the drone's pose times `pose`, scaled per axis.
struct DroneVisual {
  std::shared_ptr<const TriangleMesh> mesh;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  bool coloured = false;
};

/// Every mesh of the file, triangulated, scaled by `scale`. Throws std::runtime_error with
/// assimp's message when the file cannot be read or holds no triangles.
TriangleMesh load_triangle_mesh(const std::string& path, double scale = 1.0);

/// Unit shapes for drawing the primitive obstacles (scaled per instance): a cube of side 1, a
/// cylinder of radius 1 and height 1 along z and a sphere of radius 1, all centred on the origin.
TriangleMesh unit_box();
TriangleMesh unit_cylinder(int sides = 32);
TriangleMesh unit_sphere(int rings = 12, int segments = 24);

}  // namespace dronesim
