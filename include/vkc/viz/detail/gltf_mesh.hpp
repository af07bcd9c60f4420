/// @file
/// @brief Internals of viz/gltf.hpp: triangle meshes of the geometry primitives (box, cylinder, sphere, capsule) and
/// of triangle meshes, with normals, in single precision as glTF stores them.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "vkc/core/exceptions.hpp"
#include "vkc/model/geometry.hpp"

namespace vkc {
namespace detail {

/// One glTF primitive's vertex data: positions and unit normals (float, as glTF's POSITION and NORMAL) and triangle
/// indices, counter-clockwise seen from outside.
struct GltfMeshData {
  std::vector<Eigen::Vector3f> positions;  ///< metres, in the frame the mesh was made in
  std::vector<Eigen::Vector3f> normals;    ///< unit length, one per position
  std::vector<std::uint32_t> indices;      ///< three per triangle
};

// Append a vertex; returns its index.
inline std::uint32_t gltfVertex(GltfMeshData& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  m.positions.push_back(p.cast<float>());
  m.normals.push_back(n.normalized().cast<float>().normalized());
  return static_cast<std::uint32_t>(m.positions.size() - 1);
}

inline void gltfTriangle(GltfMeshData& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// A box of full side lengths `size`, centred at the origin: 4 vertices per face (flat normals).
inline void gltfBox(GltfMeshData& m, const Eigen::Vector3d& size) {
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;  // (u, v, axis) is right-handed
      std::uint32_t c[4];
      const double du[4] = {-1, 1, 1, -1}, dv[4] = {-1, -1, 1, 1};
      for (int k = 0; k < 4; ++k) {
        Eigen::Vector3d p;
        p[axis] = sign * h[axis];
        p[u] = du[k] * h[u];
        p[v] = dv[k] * h[v];
        c[k] = gltfVertex(m, p, n);
      }
      if (sign > 0) gltfTriangle(m, c[0], c[1], c[2]), gltfTriangle(m, c[0], c[2], c[3]);
      else gltfTriangle(m, c[0], c[2], c[1]), gltfTriangle(m, c[0], c[3], c[2]);
    }
  }
}

// A capsule along z (radius r, cylindrical part `length`), centred at the origin; length 0 is a sphere. Latitude
// rows from the top pole down; the upper hemisphere is shifted by +length/2, the lower by -length/2, so that the band
// between the two equator rows is the cylinder's side. `segments` around, `segments / 2` rows per half turn.
inline void gltfCapsule(GltfMeshData& m, double r, double length, int segments) {
  const int n = std::max(segments, 8), rows = std::max(n / 4, 2);  // rows per hemisphere (pole excluded)
  const double hz = 0.5 * length;
  const std::uint32_t top = gltfVertex(m, Eigen::Vector3d(0, 0, r + hz), Eigen::Vector3d::UnitZ());
  std::vector<std::uint32_t> prev;
  auto ring = [&](double lat, double z_offset) {  // lat: angle from +z
    std::vector<std::uint32_t> row;
    for (int i = 0; i < n; ++i) {
      const double lon = 2 * M_PI * i / n;
      const Eigen::Vector3d dir(std::sin(lat) * std::cos(lon), std::sin(lat) * std::sin(lon), std::cos(lat));
      row.push_back(gltfVertex(m, r * dir + Eigen::Vector3d(0, 0, z_offset), dir));
    }
    return row;
  };
  auto band = [&](const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {  // a above b
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      gltfTriangle(m, a[i], b[i], b[j]);
      gltfTriangle(m, a[i], b[j], a[j]);
    }
  };
  for (int k = 1; k <= rows; ++k) {  // upper hemisphere down to the equator
    const std::vector<std::uint32_t> row = ring(0.5 * M_PI * k / rows, hz);
    if (k == 1)
      for (int i = 0; i < n; ++i) gltfTriangle(m, top, row[i], row[(i + 1) % n]);
    else
      band(prev, row);
    prev = row;
  }
  for (int k = length > 0.0 ? 0 : 1; k < rows; ++k) {  // lower hemisphere from the equator (again, if a cylinder)
    const std::vector<std::uint32_t> row = ring(0.5 * M_PI + 0.5 * M_PI * k / rows, -hz);
    band(prev, row);
    prev = row;
  }
  const std::uint32_t bottom = gltfVertex(m, Eigen::Vector3d(0, 0, -r - hz), -Eigen::Vector3d::UnitZ());
  for (int i = 0; i < n; ++i) gltfTriangle(m, prev[i], bottom, prev[(i + 1) % n]);
}

// A cylinder along z (radius r, `length`), centred at the origin: a smooth side and two flat caps.
inline void gltfCylinder(GltfMeshData& m, double r, double length, int segments) {
  const int n = std::max(segments, 8);
  const double hz = 0.5 * length;
  std::vector<std::uint32_t> lo, hi;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    lo.push_back(gltfVertex(m, r * radial - Eigen::Vector3d(0, 0, hz), radial));
    hi.push_back(gltfVertex(m, r * radial + Eigen::Vector3d(0, 0, hz), radial));
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    gltfTriangle(m, lo[i], lo[j], hi[j]);
    gltfTriangle(m, lo[i], hi[j], hi[i]);
  }
  for (int side = -1; side <= 1; side += 2) {
    const Eigen::Vector3d normal(0, 0, side);
    const std::uint32_t centre = gltfVertex(m, side * hz * Eigen::Vector3d::UnitZ(), normal);
    std::vector<std::uint32_t> cap;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * M_PI * i / n;
      cap.push_back(gltfVertex(m, Eigen::Vector3d(r * std::cos(a), r * std::sin(a), side * hz), normal));
    }
    for (int i = 0; i < n; ++i) {
      const int j = (i + 1) % n;
      if (side > 0) gltfTriangle(m, centre, cap[i], cap[j]);
      else gltfTriangle(m, centre, cap[j], cap[i]);
    }
  }
}

// A triangle mesh with flat normals (three vertices per triangle); triangles of (numerically) zero area are skipped,
// as they have no normal.
inline void gltfTriangles(GltfMeshData& m, const MeshData& mesh) {
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (!(n.norm() > 1e-14)) continue;
    gltfTriangle(m, gltfVertex(m, a, n), gltfVertex(m, b, n), gltfVertex(m, c, n));
  }
}

/// The triangles of a shape placed by `origin` (positions and normals transformed into the frame `origin` maps to).
/// @param shape the shape.
/// @param origin pose of the shape's frame.
/// @param segments segments around a cylinder, sphere or capsule (>= 8).
/// @return the mesh (empty if a mesh shape has only zero-area triangles).
inline GltfMeshData gltfShapeMesh(const Shape& shape, const Eigen::Isometry3d& origin, int segments) {
  GltfMeshData m;
  switch (shape.type) {
    case ShapeType::Box: gltfBox(m, shape.size); break;
    case ShapeType::Cylinder: gltfCylinder(m, shape.radius, shape.length, segments); break;
    case ShapeType::Sphere: gltfCapsule(m, shape.radius, 0.0, segments); break;
    case ShapeType::Capsule: gltfCapsule(m, shape.radius, shape.length, segments); break;
    case ShapeType::Mesh:
      check(shape.mesh != nullptr, "glTF export: mesh shape '", shape.mesh_uri, "' has no mesh data");
      gltfTriangles(m, *shape.mesh);
      break;
  }
  const Eigen::Matrix3f R = origin.linear().cast<float>();
  const Eigen::Vector3f p = origin.translation().cast<float>();
  if (!origin.isApprox(Eigen::Isometry3d::Identity(), 0.0)) {
    for (Eigen::Vector3f& v : m.positions) v = R * v + p;
    for (Eigen::Vector3f& n : m.normals) n = (R * n).normalized();
  }
  return m;
}

}  // namespace detail
}  // namespace vkc
