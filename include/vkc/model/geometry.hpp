/// @file
/// @brief Collision and visual geometry attached to links: box, cylinder, sphere, capsule, triangle mesh.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "vkc/core/exceptions.hpp"

namespace vkc {

/// @brief The kind of a Shape.
enum class ShapeType {
  Box,       ///< axis-aligned box centred at the origin; `size` holds the full side lengths
  Cylinder,  ///< cylinder along local z centred at the origin; `radius`, `length`
  Sphere,    ///< sphere centred at the origin; `radius`
  Capsule,   ///< cylinder along local z with hemispherical caps; `radius`, `length` of the cylindrical part
  Mesh       ///< triangle mesh in the local frame (already scaled); `mesh`
};

/// @brief A triangle mesh: vertices in the shape's local frame and triangles as vertex-index triples.
struct MeshData {
  std::vector<Eigen::Vector3d> vertices;  ///< vertex positions (metres, scale applied)
  std::vector<Eigen::Vector3i> triangles; ///< indices into `vertices`, counter-clockwise seen from outside
};

/// @brief A geometric primitive or mesh in its own local frame.
///
/// Build shapes with the named constructors (box(), cylinder(), sphere(), capsule(), fromMesh()): they check the
/// sizes and throw vkc::InvalidArgument for zero, negative or non-finite values.
struct Shape {
  ShapeType type = ShapeType::Sphere;            ///< which primitive this is
  Eigen::Vector3d size = Eigen::Vector3d::Zero(); ///< Box: full side lengths along x, y, z
  double radius = 0.0;                           ///< Cylinder, Sphere, Capsule: radius
  double length = 0.0;                           ///< Cylinder, Capsule: length along local z
  std::shared_ptr<const MeshData> mesh;          ///< Mesh: the triangles (shared, never modified)
  std::string mesh_uri;                          ///< Mesh: where it came from (file path or URI), for messages

  /// @brief A box with full side lengths x, y, z.
  /// @param x side length along x (m, > 0).
  /// @param y side length along y (m, > 0).
  /// @param z side length along z (m, > 0).
  /// @return the shape.
  static Shape box(double x, double y, double z) {
    checkPositive("box size x", x);
    checkPositive("box size y", y);
    checkPositive("box size z", z);
    Shape s;
    s.type = ShapeType::Box;
    s.size = Eigen::Vector3d(x, y, z);
    return s;
  }
  /// @brief A cylinder along local z.
  /// @param radius radius (m, > 0).
  /// @param length length along z (m, > 0).
  /// @return the shape.
  static Shape cylinder(double radius, double length) {
    checkPositive("cylinder radius", radius);
    checkPositive("cylinder length", length);
    Shape s;
    s.type = ShapeType::Cylinder;
    s.radius = radius;
    s.length = length;
    return s;
  }
  /// @brief A sphere.
  /// @param radius radius (m, > 0).
  /// @return the shape.
  static Shape sphere(double radius) {
    checkPositive("sphere radius", radius);
    Shape s;
    s.type = ShapeType::Sphere;
    s.radius = radius;
    return s;
  }
  /// @brief A capsule along local z: a cylinder of the given length with hemispheres on both ends.
  /// @param radius radius (m, > 0).
  /// @param length length of the cylindrical part (m, >= 0).
  /// @return the shape.
  static Shape capsule(double radius, double length) {
    checkPositive("capsule radius", radius);
    check(std::isfinite(length) && length >= 0.0, "capsule length: expected a finite value >= 0, got ", length);
    Shape s;
    s.type = ShapeType::Capsule;
    s.radius = radius;
    s.length = length;
    return s;
  }
  /// @brief A triangle mesh.
  /// @param data the vertices and triangles (at least one triangle, indices in range).
  /// @param uri where the mesh came from, used in messages.
  /// @return the shape.
  static Shape fromMesh(std::shared_ptr<const MeshData> data, std::string uri) {
    check(data != nullptr, "mesh '", uri, "': expected mesh data, got a null pointer");
    check(!data->triangles.empty(), "mesh '", uri, "': expected at least one triangle, got none");
    const int n = static_cast<int>(data->vertices.size());
    for (const auto& t : data->triangles)
      check(t.minCoeff() >= 0 && t.maxCoeff() < n, "mesh '", uri, "': triangle index out of range (", n,
            " vertices)");
    Shape s;
    s.type = ShapeType::Mesh;
    s.mesh = std::move(data);
    s.mesh_uri = std::move(uri);
    return s;
  }

 private:
  static void checkPositive(const char* what, double v) {
    check(std::isfinite(v) && v > 0.0, what, ": expected a finite value > 0, got ", v);
  }
};

/// @brief A shape placed in a link's frame.
struct Geometry {
  Shape shape;                                            ///< the shape in its own frame
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity(); ///< pose of the shape's frame in the link frame
  std::string name;                                       ///< optional name (URDF `name` attribute)
};

/// @brief Name of a shape type, for messages and pictures.
/// @param type the shape type.
/// @return "box", "cylinder", "sphere", "capsule" or "mesh".
inline const char* toString(ShapeType type) {
  switch (type) {
    case ShapeType::Box: return "box";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::Capsule: return "capsule";
    case ShapeType::Mesh: return "mesh";
  }
  return "unknown";
}

}  // namespace vkc
