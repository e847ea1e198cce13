// Locating points in the cells of an unstructured mesh through the grid map (paper, Fig. 1).
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <random>

#include "coupling/cell_locator.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling {
namespace {

// The cases' mesh (cases/paper/case1.yaml): a 2 mm layer of 0.125 x 0.5 mm quadrangles on the
// tube, thinner than a particle's radius.
mesh::Mesh cases_mesh() {
  return mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/paper/bed_with_tube.geo",
                         {{"tube_y", 0.08},
                          {"tube_cell_size", 0.000125},
                          {"tube_layer_thickness", 0.002},
                          {"tube_face_size", 0.0005},
                          {"freeboard_cell_size", 0.012}});
}

// The point at `angle` and distance `rho` from the centre of the cases' tube (0.075, 0.08).
Vec2 around_tube(double angle, double rho) {
  return {{0.075 + rho * std::cos(angle), 0.08 + rho * std::sin(angle)}};
}

// Brute force over every cell with the area test (sum of the sub-triangle areas) is the
// reference: the grid search must give the same cell for every point inside the bed, and -1
// outside it and inside the tube.
TEST(CellLocator, MatchesBruteForceOnTheQuickBedMesh) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  auto brute = [&](const Vec2& p) {
    for (int c = 0; c < mesh.n_cells(); ++c) {
      const auto nodes = mesh.nodes_of_cell(c);
      bool in = true;
      for (std::size_t k = 0; k < nodes.size() && in; ++k) {
        const Vec3& a = mesh.points[static_cast<std::size_t>(nodes[k])];
        const Vec3& b = mesh.points[static_cast<std::size_t>(nodes[(k + 1) % nodes.size()])];
        in = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0;
      }
      if (in) return c;
    }
    return -1;
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-0.005, 0.065), uy(-0.005, 0.205);
  int inside = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 p{{ux(rng), uy(rng)}};
    const int expected = brute(p);
    ASSERT_EQ(locator.locate(p), expected) << p[0] << " " << p[1];
    inside += expected >= 0;
  }
  EXPECT_GT(inside, 2000);
  EXPECT_EQ(locator.locate({{0.03, 0.035}}), -1);  // the tube's centre
  EXPECT_LT(locator.mean_candidates(), 6.0);       // the search stays local
}

// locate_near (the void fraction's search for a particle's sample points) gives locate()'s cell
// for points up to a particle radius around a point of a known cell; and the face lines tile
// the mesh without a gap: a point on a face shared by two cells is in both, one just off it in
// exactly one (reference: locate() itself, checked against brute force above).
TEST(CellLocator, NearSearchAgreesAndFacesLeaveNoGap) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> ux(0.0, 0.06), uy(0.0, 0.2), offset(-5e-4, 5e-4);
  int tested = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 centre{{ux(rng), uy(rng)}};
    const int home = locator.locate(centre);
    if (home < 0) continue;
    const Vec2 p{{centre[0] + offset(rng), centre[1] + offset(rng)}};
    ASSERT_EQ(locator.locate_near(home, p), locator.locate(p)) << p[0] << " " << p[1];
    ++tested;
  }
  EXPECT_GT(tested, 2500);
  for (int f = 0; f < mesh.n_internal_faces(); ++f) {
    const auto nodes = mesh.nodes_of_face(f);
    const Vec3& a = mesh.points[static_cast<std::size_t>(nodes[0])];
    const Vec3& b = mesh.points[static_cast<std::size_t>(nodes[1])];
    const Vec3& s = mesh.face_area_vectors[static_cast<std::size_t>(f)];
    const double len = mesh.face_areas[static_cast<std::size_t>(f)];
    const int owner = mesh.owner[static_cast<std::size_t>(f)];
    const int neighbour = mesh.neighbour[static_cast<std::size_t>(f)];
    for (double t : {0.25, 0.5, 0.75}) {
      const Vec2 on{{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])}};
      // 1e-9 m off the face, along its normal (out of the owner, into the neighbour).
      const Vec2 in_owner{{on[0] - 1e-9 * s[0] / len, on[1] - 1e-9 * s[1] / len}};
      const Vec2 in_neighbour{{on[0] + 1e-9 * s[0] / len, on[1] + 1e-9 * s[1] / len}};
      EXPECT_TRUE(locator.contains(owner, in_owner)) << f;
      EXPECT_FALSE(locator.contains(neighbour, in_owner)) << f;
      EXPECT_TRUE(locator.contains(neighbour, in_neighbour)) << f;
      EXPECT_FALSE(locator.contains(owner, in_neighbour)) << f;
    }
  }
}

// locate_from (the void fraction's search from a particle's cell of the last step) gives
// locate()'s cell whatever the hint: the cell itself, a neighbour's, a far one, none, or a point
// on a face, where locate() takes the cell listed first and a hint must not change that
// (reference: locate(), checked against brute force above).
TEST(CellLocator, SearchFromAHintGivesTheGridsCell) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> ux(-0.002, 0.062), uy(-0.002, 0.202), step(-4e-4, 4e-4);
  std::uniform_int_distribution<int> any_cell(0, mesh.n_cells() - 1);
  int moved_out = 0;
  for (int k = 0; k < 3000; ++k) {
    const Vec2 last{{ux(rng), uy(rng)}};
    const int hint = locator.locate(last);
    const Vec2 p{{last[0] + step(rng), last[1] + step(rng)}};
    const int expected = locator.locate(p);
    ASSERT_EQ(locator.locate_from(hint, p), expected) << p[0] << " " << p[1];
    ASSERT_EQ(locator.locate_from(any_cell(rng), p), expected) << p[0] << " " << p[1];
    ASSERT_EQ(locator.locate_from(-1, p), expected);
    moved_out += hint >= 0 && expected != hint;
  }
  EXPECT_GT(moved_out, 300);  // many steps cross into a neighbour
  for (int f = 0; f < mesh.n_internal_faces(); ++f) {
    const auto nodes = mesh.nodes_of_face(f);
    const Vec3& a = mesh.points[static_cast<std::size_t>(nodes[0])];
    const Vec3& b = mesh.points[static_cast<std::size_t>(nodes[1])];
    const Vec2 on{{0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])}};
    for (int hint :
         {mesh.owner[static_cast<std::size_t>(f)], mesh.neighbour[static_cast<std::size_t>(f)]}) {
      ASSERT_EQ(locator.locate_from(hint, on), locator.locate(on)) << f;
    }
  }
}

// On the five cases' mesh the tube carries a layer of quadrangles 0.125 mm thick at the wall, so
// a bead's sample points (up to its 0.5 mm radius from its centre) and its move over a gas step
// lie several cells away: the walk of locate_near and locate_from must still give locate()'s
// cell (reference: locate(), checked against brute force above).
TEST(CellLocator, WalkThroughTheTubesWallLayerGivesTheGridsCell) {
  const auto mesh = cases_mesh();
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), gap(0.0, 1.5e-3);
  std::uniform_real_distribution<double> offset(-5e-4, 5e-4);
  int tested = 0, crossed = 0;
  for (int k = 0; k < 4000; ++k) {
    // A centre within 1.5 mm of the tube (radius 20 mm, centre (0.075, 0.08)).
    const double a = angle(rng), rho = 0.0205 + gap(rng);
    const Vec2 centre = around_tube(a, rho);
    const int home = locator.locate(centre);
    ASSERT_GE(home, 0);
    const Vec2 p{{centre[0] + offset(rng), centre[1] + offset(rng)}};
    const int expected = locator.locate(p);
    if (expected < 0) continue;  // inside the tube
    ASSERT_EQ(locator.locate_near(home, p), expected) << p[0] << " " << p[1];
    ASSERT_EQ(locator.locate_from(home, p), expected) << p[0] << " " << p[1];
    ++tested;
    // More than one cell away: not home, and not across one of home's faces.
    const auto faces = mesh.faces_of_cell(home);
    bool neighbour = expected == home;
    for (int f : faces) {
      neighbour =
          neighbour || mesh.owner[static_cast<std::size_t>(f)] == expected ||
          (f < mesh.n_internal_faces() && mesh.neighbour[static_cast<std::size_t>(f)] == expected);
    }
    crossed += !neighbour;
  }
  EXPECT_GT(tested, 3000);
  EXPECT_GT(crossed, 1000);  // most points lie two or more cells away from the centre's
}

// The void fraction's search with the faces near the particle listed once (near_faces) gives
// the cell of the full walk (locate_near(home, p)) for every point within the radius, in the
// tube's wall layer where a particle spans several cells and in the larger cells around it,
// where a face's cell beyond is listed and taken without a walk; no face listed means the disk
// lies in the cell. Reference: locate_near(home, p), checked against the grid above.
TEST(CellLocator, NearFacesGiveTheFullWalksCell) {
  const auto mesh = cases_mesh();
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), gap(0.0, 0.04);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = 5e-4;
  int straddling = 0, whole = 0, beyond = 0, walked = 0;
  for (int k = 0; k < 2000; ++k) {
    const double a = angle(rng), rho = 0.0205 + gap(rng);
    const Vec2 centre = around_tube(a, rho);
    const int home = locator.locate(centre);
    ASSERT_GE(home, 0);
    const CellLocator::NearFaces near = locator.near_faces(home, centre, r);
    (near.count == 0 ? whole : straddling) += 1;
    for (int i = 0; i < near.count && near.all_listed(); ++i) {
      (near.beyond[static_cast<std::size_t>(i)] >= 0 ? beyond : walked) += 1;
    }
    for (int j = 0; j < 16; ++j) {
      // Uniform in the disk, up to 0.999 r (the sample points' largest radius is below r).
      const double t = angle(rng), s = 0.999 * r * std::sqrt(unit(rng));
      const Vec2 p{{centre[0] + s * std::cos(t), centre[1] + s * std::sin(t)}};
      const int expected = locator.locate_near(home, p);
      ASSERT_EQ(locator.locate_near(home, near, p), expected) << p[0] << " " << p[1];
      if (near.count == 0) {
        ASSERT_EQ(expected, home);
      }
    }
  }
  EXPECT_GT(straddling, 500);  // the layer's thin cells and the small ones around it
  EXPECT_GT(whole, 200);
  EXPECT_GT(beyond, 200);  // faces whose cell beyond holds the disk's part past them
  EXPECT_GT(walked, 200);  // faces past which the disk reaches further cells, or the tube
}

// A disk across one face into a cell that holds the rest of it: beyond_the_face's bits give
// each point's cell as the full walk does (reference: locate_near(home, p), checked above).
TEST(CellLocator, OneFaceAcrossGivesTheFullWalksCells) {
  const auto mesh = cases_mesh();
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), gap(0.0, 0.04);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = 5e-4;
  int disks = 0, beyond = 0, home = 0;
  for (int k = 0; k < 4000; ++k) {
    const double a = angle(rng), rho = 0.0205 + gap(rng);
    const Vec2 centre = around_tube(a, rho);
    const CellLocator::Disk disk = locator.locate_disk(-1, centre, r);
    ASSERT_GE(disk.cell, 0);
    if (disk.near.count != 1 || disk.near.beyond[0] < 0) continue;
    std::vector<Vec2> points;
    for (int j = 0; j < 16; ++j) {
      const double t = angle(rng), s = 0.999 * std::sqrt(unit(rng));
      points.push_back({{s * std::cos(t), s * std::sin(t)}});
    }
    const std::uint64_t bits = locator.beyond_the_face(disk, centre, r, points);
    for (std::size_t j = 0; j < points.size(); ++j) {
      const int expected = locator.locate_near(disk.cell, centre + r * points[j]);
      const bool past = ((bits >> j) & 1U) != 0;
      ASSERT_EQ(past ? disk.near.beyond[0] : disk.cell, expected) << centre[0] << " " << centre[1];
      (past ? beyond : home) += 1;
    }
    ++disks;
  }
  EXPECT_GT(disks, 300);
  EXPECT_GT(beyond, 1000);
  EXPECT_GT(home, 1000);
}

// locate_disk (a particle's cell and its faces within the radius, in one pass) gives
// locate_from's cell and near_faces' list, whatever the hint, in the wall layer and around it.
// Reference: locate_from and near_faces, checked above.
TEST(CellLocator, DiskGivesTheCellAndTheNearFacesOfTheTwoSearches) {
  const auto mesh = cases_mesh();
  const CellLocator locator(mesh, 1.25e-3);
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi), gap(0.0, 0.04);
  std::uniform_real_distribution<double> step(-4e-4, 4e-4);
  std::uniform_int_distribution<int> any_cell(0, mesh.n_cells() - 1);
  const double r = 5e-4;
  int listed = 0;
  for (int k = 0; k < 3000; ++k) {
    const double a = angle(rng), rho = 0.0195 + gap(rng);  // some centres inside the tube
    const Vec2 last = around_tube(a, rho);
    const Vec2 centre{{last[0] + step(rng), last[1] + step(rng)}};
    for (int hint : {locator.locate(last), any_cell(rng), -1}) {
      const CellLocator::Disk disk = locator.locate_disk(hint, centre, r);
      const int cell = locator.locate_from(hint, centre);
      ASSERT_EQ(disk.cell, cell) << centre[0] << " " << centre[1];
      if (cell < 0) {
        ASSERT_EQ(disk.near.count, 0);
        continue;
      }
      const CellLocator::NearFaces near = locator.near_faces(cell, centre, r);
      ASSERT_EQ(disk.near.count, near.count);
      for (int i = 0; i < near.count && near.all_listed(); ++i) {
        const auto j = static_cast<std::size_t>(i);
        ASSERT_EQ(disk.near.edge[j], near.edge[j]);
        ASSERT_EQ(disk.near.beyond[j], near.beyond[j]);
        ++listed;
      }
    }
  }
  EXPECT_GT(listed, 2000);
}

// A cell with more near faces than NearFaces holds (a 12-sided polygon, a disk reaching all its
// faces) falls back to the full walk: the same cells.
TEST(CellLocator, NearFacesOfAManySidedCellFallBackToTheFullWalk) {
  mesh::MeshInput in;
  const int sides = 12;
  mesh::BoundaryGroup wall{"wall", {}};
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / sides;
    in.points.push_back({{std::cos(a), std::sin(a), 0.0}});
    wall.edges.push_back({k, (k + 1) % sides});
  }
  in.cell_nodes.resize(sides);
  for (int k = 0; k < sides; ++k) in.cell_nodes[static_cast<std::size_t>(k)] = k;
  in.cell_node_offsets = {0, sides};
  in.boundary.push_back(wall);
  const mesh::Mesh mesh = mesh::build_mesh(in);
  const CellLocator locator(mesh, 0.5);
  const CellLocator::NearFaces near = locator.near_faces(0, {{0.0, 0.0}}, 1.0);
  EXPECT_FALSE(near.all_listed());
  EXPECT_GT(near.count, 0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.999, 0.999);
  int outside = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{{u(rng), u(rng)}};
    if (p[0] * p[0] + p[1] * p[1] >= 0.998) continue;
    const int expected = locator.locate_near(0, p);
    ASSERT_EQ(locator.locate_near(0, near, p), expected);
    outside += expected < 0;
  }
  EXPECT_GT(outside, 0);  // some points lie beyond the faces (the polygon is inside the circle)
}

}  // namespace
}  // namespace ember::coupling
