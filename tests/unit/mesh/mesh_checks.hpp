// Invariants every Mesh must satisfy, shared by the builder and reader tests.
#pragma once

#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh.hpp"

namespace ember::mesh::testing {

// The outward area vectors of a closed cell sum to zero (divergence theorem applied to a
// constant field), to round-off relative to the cell's perimeter.
inline void expect_closed_cells(const Mesh& mesh) {
  for (int c = 0; c < mesh.n_cells(); ++c) {
    Vec3 sum{};
    double perimeter = 0.0;
    for (int f : mesh.faces_of_cell(c)) {
      const double sign = mesh.owner[f] == c ? 1.0 : -1.0;
      sum += sign * mesh.face_area_vectors[f];
      perimeter += mesh.face_areas[f];
    }
    ASSERT_LT(norm(sum), 1e-12 * perimeter) << "cell " << c;
  }
}

// Owner/neighbour addressing, patch tiling, cell-face lists and orientation agree.
inline void expect_consistent_addressing(const Mesh& mesh) {
  const int n_internal = mesh.n_internal_faces();
  ASSERT_EQ(mesh.face_node_offsets.size(), static_cast<std::size_t>(mesh.n_faces()) + 1);
  ASSERT_EQ(mesh.cell_face_offsets.size(), static_cast<std::size_t>(mesh.n_cells()) + 1);
  for (int c = 0; c < mesh.n_cells(); ++c) ASSERT_GT(mesh.cell_volumes[c], 0.0) << "cell " << c;
  for (int f = 0; f < mesh.n_faces(); ++f) {
    ASSERT_EQ(mesh.nodes_of_face(f).size(), 2u);
    const int own = mesh.owner[f];
    ASSERT_GE(own, 0);
    ASSERT_LT(own, mesh.n_cells());
    // The face is listed by its owner (and neighbour), and nowhere else.
    int listed = 0;
    for (int g : mesh.faces_of_cell(own)) listed += g == f;
    ASSERT_EQ(listed, 1) << "face " << f;
    // The area vector points out of the owner: towards the face from the owner's centroid
    // (cells are convex, so the centroid is inside).
    ASSERT_GT(dot(mesh.face_area_vectors[f], mesh.face_centres[f] - mesh.cell_centres[own]), 0.0);
    if (f < n_internal) {
      const int nei = mesh.neighbour[f];
      ASSERT_GT(nei, own) << "face " << f;  // upper-triangular order
      listed = 0;
      for (int g : mesh.faces_of_cell(nei)) listed += g == f;
      ASSERT_EQ(listed, 1) << "face " << f;
      ASSERT_GT(dot(mesh.face_area_vectors[f], mesh.face_deltas[f]), 0.0) << "face " << f;
      ASSERT_GT(mesh.face_weights[f], 0.0);
      ASSERT_LT(mesh.face_weights[f], 1.0);
      if (f > 0) {
        // Internal faces sorted by owner, then neighbour.
        const bool ordered =
            mesh.owner[f - 1] < own || (mesh.owner[f - 1] == own && mesh.neighbour[f - 1] < nei);
        ASSERT_TRUE(ordered) << "face " << f;
      }
    } else {
      ASSERT_EQ(mesh.face_weights[f], 1.0);
    }
  }
  // Patches tile the boundary faces, in order.
  int next = n_internal;
  for (const Patch& p : mesh.patches) {
    ASSERT_EQ(p.start, next) << p.name;
    next = p.end();
  }
  ASSERT_EQ(next, mesh.n_faces());
  for (int f : mesh.cell_faces) ASSERT_GE(f, 0);
}

inline double total_volume(const Mesh& mesh) {
  double sum = 0.0;
  for (double v : mesh.cell_volumes) sum += v;
  return sum;
}

}  // namespace ember::mesh::testing
