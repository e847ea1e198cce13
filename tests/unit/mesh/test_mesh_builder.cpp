// Mesh topology and geometry on meshes built without Gmsh, where every value is known exactly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "mesh/mesh_builder.hpp"
#include "mesh_checks.hpp"

namespace ember::mesh {
namespace {

using testing::expect_closed_cells;
using testing::expect_consistent_addressing;
using ::testing::HasSubstr;
using testing::total_volume;

TEST(RectangleMesh, CountsAndExactGeometry) {
  const Mesh mesh = make_rectangle_mesh(4, 3, 2.0, 1.5);
  // Structured nx x ny grid: nx*ny cells, (nx-1)*ny + nx*(ny-1) internal edges,
  // 2*(nx+ny) boundary edges.
  EXPECT_EQ(mesh.n_cells(), 12);
  EXPECT_EQ(mesh.n_internal_faces(), 3 * 3 + 4 * 2);
  EXPECT_EQ(mesh.n_boundary_faces(), 2 * (4 + 3));
  EXPECT_EQ(mesh.n_points(), 5 * 4);
  expect_consistent_addressing(mesh);
  expect_closed_cells(mesh);
  // Cells of 0.5 x 0.5: area 0.25 each, total the rectangle's 3.0.
  EXPECT_NEAR(total_volume(mesh), 3.0, 1e-14);
  // Cell 0 is the lower-left square: centroid at its centre.
  EXPECT_NEAR(mesh.cell_centres[0][0], 0.25, 1e-15);
  EXPECT_NEAR(mesh.cell_centres[0][1], 0.25, 1e-15);
  // Uniform grid: every internal face halfway between its cell centres.
  for (int f = 0; f < mesh.n_internal_faces(); ++f) {
    EXPECT_NEAR(mesh.face_weights[f], 0.5, 1e-14);
    EXPECT_NEAR(mesh.face_owner_distances[f], 0.25, 1e-14);
    EXPECT_NEAR(mesh.face_neighbour_distances[f], 0.25, 1e-14);
    EXPECT_NEAR(mesh.face_areas[f], 0.5, 1e-14);
  }
  EXPECT_EQ(mesh.patch_names(), (std::vector<std::string>{"bottom", "right", "top", "left"}));
  // Boundary normals point out of the domain: -y on the bottom, +x on the right.
  const Patch& bottom = mesh.patch("bottom");
  EXPECT_EQ(bottom.size, 4);
  for (int f = bottom.start; f < bottom.end(); ++f) {
    EXPECT_NEAR(mesh.face_area_vectors[f][1], -0.5, 1e-14);
    EXPECT_EQ(mesh.patch_of_face(f), 0);
  }
  const Patch& right = mesh.patch("right");
  for (int f = right.start; f < right.end(); ++f)
    EXPECT_NEAR(mesh.face_area_vectors[f][0], 0.5, 1e-14);
  EXPECT_EQ(mesh.patch_of_face(0), -1);
  EXPECT_DOUBLE_EQ(mesh.bounding_box().max[0], 2.0);
  EXPECT_DOUBLE_EQ(mesh.bounding_box().max[1], 1.5);
}

TEST(RectangleMesh, MissingPatchListsNames) {
  const Mesh mesh = make_rectangle_mesh(2, 2, 1.0, 1.0);
  try {
    (void)mesh.patch("inlet");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no boundary patch named 'inlet'"));
    EXPECT_THAT(e.what(), HasSubstr("bottom, right, top, left"));
  }
}

TEST(RectangleMesh, WallSegmentsShareCornerVertices) {
  const Mesh mesh = make_rectangle_mesh(3, 2, 3.0, 2.0);
  const std::vector<std::string> names{"bottom", "right", "top", "left"};
  const WallSegments walls = mesh.wall_segments(names);
  // The whole boundary is one closed polygon: as many vertices as segments, each vertex the end
  // of exactly two segments (the corners join two patches).
  EXPECT_EQ(walls.segments.size(), 10u);
  EXPECT_EQ(walls.vertices.size(), 10u);
  for (std::size_t v = 0; v < walls.vertices.size(); ++v) {
    EXPECT_EQ(walls.segments_of_vertex(static_cast<int>(v)).size(), 2u);
  }
  // Segment i's end 1 is the end 0 of exactly one segment (a consistent walk).
  for (const auto& s : walls.segments) {
    int next = 0;
    for (const auto& t : walls.segments) next += t[0] == s[1];
    EXPECT_EQ(next, 1);
  }
  // The corner (0, 0): its two segments come from "bottom" and "left".
  const auto bottom_faces = mesh.patch_segment_nodes("bottom");
  EXPECT_EQ(bottom_faces.size(), 3u);
  int corner = -1;
  for (std::size_t v = 0; v < walls.vertices.size(); ++v) {
    if (norm(walls.vertices[v]) < 1e-15) corner = static_cast<int>(v);
  }
  ASSERT_GE(corner, 0);
  std::vector<std::string> patches;
  for (int s : walls.segments_of_vertex(corner)) {
    patches.push_back(mesh.patches[walls.segment_patches[s]].name);
  }
  std::sort(patches.begin(), patches.end());
  EXPECT_EQ(patches, (std::vector<std::string>{"bottom", "left"}));
}

// Two triangles making the unit square, the second given clockwise.
MeshInput two_triangles() {
  MeshInput input;
  input.source = "two.msh";
  input.points = {Vec3{{0, 0, 0}}, Vec3{{1, 0, 0}}, Vec3{{1, 1, 0}}, Vec3{{0, 1, 0}}};
  input.add_cell({0, 1, 2});
  input.add_cell({0, 3, 2});  // clockwise
  input.boundary = {{"wall", {{0, 1}, {1, 2}, {2, 3}, {3, 0}}}};
  return input;
}

TEST(BuildMesh, ReorientsClockwiseCells) {
  const Mesh mesh = build_mesh(two_triangles());
  ASSERT_EQ(mesh.n_cells(), 2);
  EXPECT_EQ(mesh.n_internal_faces(), 1);
  EXPECT_NEAR(mesh.cell_volumes[1], 0.5, 1e-15);
  // Triangle (0,0), (0,1), (1,1): centroid is the vertex mean.
  EXPECT_NEAR(mesh.cell_centres[1][0], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(mesh.cell_centres[1][1], 2.0 / 3.0, 1e-15);
  expect_consistent_addressing(mesh);
  expect_closed_cells(mesh);
}

TEST(BuildMesh, DropsUnreferencedPoints) {
  MeshInput input = two_triangles();
  input.points.push_back(Vec3{{5, 5, 0}});  // a .geo's tube centre, say
  const Mesh mesh = build_mesh(std::move(input));
  EXPECT_EQ(mesh.n_points(), 4);
  EXPECT_DOUBLE_EQ(mesh.bounding_box().max[0], 1.0);
}

TEST(BuildMesh, DegenerateCellIsAnError) {
  MeshInput input = two_triangles();
  input.points.push_back(Vec3{{2, 0, 0}});
  input.add_cell({0, 1, 4});  // three collinear points
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("two.msh: degenerate cell at (1, 0): zero area"));
  }
}

// Found by tests/fuzz/fuzz_mesh_builder.cpp: a quadrilateral whose last two nodes are distinct
// points at one position has a nonzero area but a face of zero length (no normal); build_mesh
// returned it.
TEST(BuildMesh, CoincidentNodesAreAnError) {
  MeshInput input;
  input.source = "duplicate.msh";
  input.points = {Vec3{{0, 0, 0}}, Vec3{{1, 0, 0}}, Vec3{{1, 1, 0}}, Vec3{{1, 1, 0}}};
  input.add_cell({0, 1, 2, 3});
  input.boundary = {{"wall", {{0, 1}, {1, 2}, {2, 3}, {3, 0}}}};
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    // The centre named is the mean of the four nodes.
    EXPECT_THAT(e.what(), HasSubstr("duplicate.msh: degenerate cell at (0.75, 0.5): nodes 2 and 3 "
                                    "are both at (1, 1)"));
  }
}

TEST(BuildMesh, BowTieQuadrilateralIsAnError) {
  MeshInput input;
  input.source = "bowtie.msh";
  input.points = {Vec3{{0, 0, 0}}, Vec3{{1, 0, 0}}, Vec3{{0, 1, 0}}, Vec3{{2, 1, 0}}};
  input.add_cell({0, 1, 2, 3});  // edges 1-2 and 3-0 cross; shoelace area is still nonzero
  input.boundary = {{"wall", {{0, 1}, {1, 2}, {2, 3}, {3, 0}}}};
  EXPECT_THROW((void)build_mesh(std::move(input)), InputError);
}

TEST(BuildMesh, UnassignedBoundaryFaceNamesItsPosition) {
  MeshInput input = two_triangles();
  input.boundary = {{"wall", {{0, 1}, {1, 2}, {2, 3}}}};  // left side (x = 0) missing
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("two.msh: boundary face at (0, 0.5) belongs to no physical "
                                    "group; name every boundary curve"));
  }
}

TEST(BuildMesh, FaceInTwoPatchesIsAnError) {
  MeshInput input = two_triangles();
  input.boundary.push_back({"other", {{1, 0}}});
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("belongs to both 'wall' and 'other'"));
  }
}

TEST(BuildMesh, PatchEdgeInsideTheDomainIsAnError) {
  MeshInput input = two_triangles();
  input.boundary.push_back({"diagonal", {{0, 2}}});
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("boundary 'diagonal' is not on the boundary"));
  }
}

TEST(BuildMesh, EdgeSharedByThreeCellsIsAnError) {
  MeshInput input = two_triangles();
  input.points.push_back(Vec3{{2, 0.5, 0}});
  input.add_cell({0, 2, 4});  // a third cell on the diagonal
  try {
    (void)build_mesh(std::move(input));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("shared by 3 cells"));
  }
}

}  // namespace
}  // namespace ember::mesh
