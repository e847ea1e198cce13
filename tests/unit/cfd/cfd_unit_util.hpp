// A distorted quadrilateral mesh for the cfd unit tests: make_rectangle_mesh with its interior
// points moved, so that faces are non-orthogonal and cell centres off the face normals.
#pragma once

#include <cmath>

#include "mesh/mesh_builder.hpp"

namespace ember::cfd::testing {

inline mesh::Mesh distorted_mesh(int n) {
  mesh::Mesh m = mesh::make_rectangle_mesh(n, n, 1.0, 1.0);
  const double h = 1.0 / n;
  for (Vec3& p : m.points) {
    const bool boundary = p[0] < 1e-12 || p[0] > 1.0 - 1e-12 || p[1] < 1e-12 || p[1] > 1.0 - 1e-12;
    if (boundary) continue;
    // A smooth deterministic shuffle of up to 0.25 h in each direction.
    p[0] += 0.25 * h * std::sin(12.9898 * p[0] + 78.233 * p[1]);
    p[1] += 0.25 * h * std::cos(39.3468 * p[0] + 11.135 * p[1]);
  }
  mesh::compute_geometry(m);
  return m;
}

}  // namespace ember::cfd::testing
