// Locating points in the cells of an unstructured mesh through the grid map (paper, Fig. 1).
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "coupling/cell_locator.hpp"
#include "mesh/gmsh_reader.hpp"

namespace ember::coupling {
namespace {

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

}  // namespace
}  // namespace ember::coupling
