// The tube's angular bins (DESIGN.md: 0 at the top, clockwise, 24 bins of 15 degrees).
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>

#include "coupling/tube_bins.hpp"
#include "dem/walls_from_mesh.hpp"
#include "mesh/gmsh_reader.hpp"

namespace ember::coupling {
namespace {

class PaperTube : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    mesh_ = new mesh::Mesh(
        mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/paper/bed_with_tube.geo"));
  }
  static void TearDownTestSuite() { delete mesh_; }
  static mesh::Mesh* mesh_;
};
mesh::Mesh* PaperTube::mesh_ = nullptr;

constexpr double kDepth = 1e-3;
const Vec2 kCentre{{0.075, 0.08}};

// The convention: top 0, right (+x) 90, bottom 180, left 270 degrees; the paper's probe angles
// 7.5, 52.5, 97.5, 142.5, 187.5 fall in bins 0, 3, 6, 9, 12.
TEST_F(PaperTube, AnglesGoClockwiseFromTheTop) {
  const TubeBins bins(*mesh_, "tube", kCentre, kDepth);
  EXPECT_DOUBLE_EQ(bins.angle_of({{0.075, 0.1}}), 0.0);
  EXPECT_DOUBLE_EQ(bins.angle_of({{0.095, 0.08}}), 90.0);
  EXPECT_DOUBLE_EQ(bins.angle_of({{0.075, 0.06}}), 180.0);
  EXPECT_DOUBLE_EQ(bins.angle_of({{0.055, 0.08}}), 270.0);
  const double probes[] = {7.5, 52.5, 97.5, 142.5, 187.5};
  for (int k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(bins.bin_centre(3 * k), probes[k]);
}

// Areas: they add up to the polygon's perimeter times the depth, and are near pi D / 24 each.
TEST_F(PaperTube, BinAreasAddUpToTheTubeSurface) {
  const TubeBins bins(*mesh_, "tube", kCentre, kDepth);
  double perimeter = 0;
  for (const auto& s : mesh_->patch_segments("tube")) perimeter += norm(s[1] - s[0]);
  double total = 0;
  for (double a : bins.area()) {
    total += a;
    EXPECT_NEAR(a, std::numbers::pi * 0.04 / 24 * kDepth,
                0.3 * std::numbers::pi * 0.04 / 24 * kDepth);
  }
  EXPECT_NEAR(total, perimeter * kDepth, 1e-15);
}

// A heat flow proportional to each tube segment's length (the same flux everywhere) gives the
// same particle-tube coefficient in every bin: h = flux / (depth (T_w - T_bed)). Heat on other
// walls is ignored; a uniform void fraction gives its solids fraction in every bin.
TEST_F(PaperTube, UniformFluxGivesUniformCoefficient) {
  const TubeBins bins(*mesh_, "tube", kCentre, kDepth);
  dem::WallProperties tube_wall, side;
  tube_wall.name = "tube";
  side.name = "walls";
  const dem::WallSet walls = dem::walls_from_mesh(*mesh_, {side, tube_wall});
  std::vector<double> heat(walls.feature_count(), 0.0);
  const double flux = 2.0;  // W per m of tube
  for (std::size_t s = 0; s < walls.segments.size(); ++s) {
    const double length =
        norm(walls.vertices[walls.segments[s][1]] - walls.vertices[walls.segments[s][0]]);
    heat[s] = walls.segment_wall[s] == 1 ? flux * length : 99.0;
  }
  const auto h = bins.particle_tube_h(walls, 1, heat, 373, 273);
  for (double v : h) EXPECT_NEAR(v, flux / (kDepth * 100), 1e-9 * flux / (kDepth * 100));
  const auto solids = bins.solids_fraction(std::vector<double>(mesh_->n_cells(), 0.6));
  for (double s : solids) EXPECT_NEAR(s, 0.4, 1e-12);
}

}  // namespace
}  // namespace ember::coupling
