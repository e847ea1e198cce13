// Mesh quality figures against meshes whose answers are known by construction.
#include <gtest/gtest.h>

#include <cmath>

#include "mesh/mesh_builder.hpp"
#include "mesh/mesh_quality.hpp"

namespace ember::mesh {
namespace {

// A rectangle of 4 x 2 rectangular cells of 0.5 x 0.25: orthogonal (0 degrees), unskewed (the
// centre line crosses every face at its centre), aspect ratio 0.5 / 0.25 = 2 in every cell.
TEST(MeshQuality, RectangularCellsAreOrthogonalAndUnskewed) {
  const Mesh m = make_rectangle_mesh(4, 2, 2.0, 0.5);
  const MeshQuality q = mesh_quality(m);
  EXPECT_NEAR(q.max_non_orthogonality, 0.0, 1e-6);
  EXPECT_NEAR(q.max_skewness, 0.0, 1e-12);
  EXPECT_NEAR(q.max_aspect_ratio, 2.0, 1e-12);
  EXPECT_EQ(q.quadrilaterals, 8);
  EXPECT_EQ(q.triangles, 0);
}

// Two right triangles making a unit square, split along the diagonal from (0,0) to (1,1).
TEST(MeshQuality, TwoTrianglesOfASquare) {
  MeshInput in;
  in.points = {{{0, 0, 0}}, {{1, 0, 0}}, {{1, 1, 0}}, {{0, 1, 0}}};
  in.add_cell({0, 1, 2});
  in.add_cell({0, 2, 3});
  in.boundary = {{"outline", {{0, 1}, {1, 2}, {2, 3}, {3, 0}}}};
  const Mesh m = build_mesh(in);
  const MeshQuality q = mesh_quality(m);
  // The shared face is the diagonal (0,0)-(1,1), normal along (1,-1); the centroids are
  // (2/3, 1/3) and (1/3, 2/3): their difference is along (1,-1) too, so the face is orthogonal,
  // and the centre line crosses the diagonal at (1/2, 1/2), its centre: no skewness.
  EXPECT_NEAR(q.max_non_orthogonality, 0.0, 1e-6);
  EXPECT_NEAR(q.max_skewness, 0.0, 1e-12);
  EXPECT_NEAR(q.max_aspect_ratio, std::sqrt(2.0), 1e-12);  // diagonal over a side
  EXPECT_EQ(q.triangles, 2);
}

}  // namespace
}  // namespace ember::mesh
