// Mesh topology and geometry on meshes built without Gmsh, where every value is known exactly.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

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

// A 6 x 4 grid of unit squares, the odd ones split into two triangles, with its four sides
// as patches: points and cells in row order.
MeshInput mixed_grid() {
  MeshInput input;
  input.source = "grid.msh";
  const int nx = 6, ny = 4;
  const auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) input.points.push_back(Vec3{{0.1 * i, 0.1 * j, 0}});
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if ((i + j) % 2 == 0) {
        input.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        input.add_cell({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        input.add_cell({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  }
  BoundaryGroup bottom{"bottom", {}}, right{"right", {}}, top{"top", {}}, left{"left", {}};
  for (int i = 0; i < nx; ++i) {
    bottom.edges.push_back({id(i, 0), id(i + 1, 0)});
    top.edges.push_back({id(i, ny), id(i + 1, ny)});
  }
  for (int j = 0; j < ny; ++j) {
    right.edges.push_back({id(nx, j), id(nx, j + 1)});
    left.edges.push_back({id(0, j), id(0, j + 1)});
  }
  input.boundary = {bottom, right, top, left};
  return input;
}

// The same cells, points and patch edges in other orders, each cell's node cycle from another
// node and some edges reversed: what Gmsh may give for one .geo in two processes (its boundary
// layers follow memory addresses).
MeshInput shuffled(const MeshInput& in, unsigned seed) {
  std::mt19937 random(seed);
  MeshInput out;
  out.source = in.source;
  std::vector<int> point_order(in.points.size());
  std::iota(point_order.begin(), point_order.end(), 0);
  std::shuffle(point_order.begin(), point_order.end(), random);
  std::vector<int> new_index(in.points.size());
  for (std::size_t k = 0; k < point_order.size(); ++k) {
    new_index[static_cast<std::size_t>(point_order[k])] = static_cast<int>(k);
    out.points.push_back(in.points[static_cast<std::size_t>(point_order[k])]);
  }
  std::vector<int> cells(in.cell_node_offsets.size() - 1);
  std::iota(cells.begin(), cells.end(), 0);
  std::shuffle(cells.begin(), cells.end(), random);
  for (int c : cells) {
    const int begin = in.cell_node_offsets[c], n = in.cell_node_offsets[c + 1] - begin;
    const int start = static_cast<int>(random() % static_cast<unsigned>(n));
    for (int k = 0; k < n; ++k) {
      out.cell_nodes.push_back(
          new_index[static_cast<std::size_t>(in.cell_nodes[begin + (start + k) % n])]);
    }
    out.cell_node_offsets.push_back(static_cast<int>(out.cell_nodes.size()));
  }
  out.boundary = in.boundary;
  for (BoundaryGroup& g : out.boundary) {
    for (auto& e : g.edges) {
      for (int& v : e) v = new_index[static_cast<std::size_t>(v)];
      if (random() % 2 == 0) std::swap(e[0], e[1]);
    }
    std::shuffle(g.edges.begin(), g.edges.end(), random);
  }
  return out;
}

// canonical_order numbers points and cells by position only: the grid and three shuffles of it
// give the same mesh, array for array, and the same fingerprint; without it the shuffles differ.
TEST(CanonicalOrder, TheSameMeshFromAnyInputOrder) {
  MeshInput reference = mixed_grid();
  canonical_order(reference);
  const Mesh a = build_mesh(reference);
  expect_consistent_addressing(a);
  expect_closed_cells(a);
  for (unsigned seed : {1U, 2U, 3U}) {
    const MeshInput input = shuffled(mixed_grid(), seed);
    EXPECT_NE(mesh_fingerprint(build_mesh(input)), mesh_fingerprint(a)) << seed;
    MeshInput ordered = input;
    canonical_order(ordered);
    const Mesh b = build_mesh(ordered);
    EXPECT_EQ(mesh_fingerprint(b), mesh_fingerprint(a)) << seed;
    EXPECT_EQ(b.cell_nodes, a.cell_nodes) << seed;
    EXPECT_EQ(b.face_nodes, a.face_nodes) << seed;
    EXPECT_EQ(b.owner, a.owner) << seed;
    EXPECT_EQ(b.neighbour, a.neighbour) << seed;
    ASSERT_EQ(b.points.size(), a.points.size());
    for (std::size_t v = 0; v < a.points.size(); ++v) {
      EXPECT_EQ(b.points[v][0], a.points[v][0]);
      EXPECT_EQ(b.points[v][1], a.points[v][1]);
    }
    ASSERT_EQ(b.patches.size(), a.patches.size());
    for (std::size_t k = 0; k < a.patches.size(); ++k) {
      EXPECT_EQ(b.patches[k].name, a.patches[k].name);
      EXPECT_EQ(b.patches[k].start, a.patches[k].start);
      EXPECT_EQ(b.patches[k].size, a.patches[k].size);
    }
  }
}

// A node that is not finite (a damaged file) cannot be ordered: an InputError names it.
TEST(CanonicalOrder, NonFiniteNodeIsAnError) {
  MeshInput input = two_triangles();
  input.points[2][1] = std::nan("");
  try {
    canonical_order(input);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("two.msh: node 2 is at (1, nan); coordinates must be finite"));
  }
}

}  // namespace
}  // namespace ember::mesh
