// The settled Case 1 bed, filled and settled by `ember run cases/paper/case1_fill.yaml`:
// nothing outside the walls or inside the tube, no deep overlap, and a bed depth that matches
// the particle count at a random-packing area fraction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "app/case_setup.hpp"
#include "dem/walls.hpp"
#include "io/restart.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;

TEST(SettledBed, Case1BedIsContainedUnoverlappedAndOfTheRightDepth) {
  const fs::path case_file = fs::path(EMBER_SOURCE_DIR) / "cases/paper/case1_fill.yaml";
  const fs::path out = fs::temp_directory_path() / "ember_settled_case1";
  const std::string cmd = std::string(EMBER_EXECUTABLE) + " run " + case_file.string() + " -o " +
                          out.string() + " --overwrite > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const CaseSetup setup = prepare_case(case_file);
  const io::RestartData bed = io::read_restart(out / "packed_bed.h5");
  const auto& p = bed.particles;
  ASSERT_EQ(p.size(), 17100U);  // Table 2, Case 1
  const double d = 1e-3, tolerance = 0.01 * d;

  // Inside the domain and at most 1% of d into any wall segment (the tube included). The tube
  // is a polygon: its flat faces lie up to R (1 - cos(pi/N)) inside the 20 mm circle.
  const Vec2 tube{{0.075, 0.08}};
  double tube_inradius = 1.0;
  for (const auto& s : setup.mesh.patch_segments("tube")) {
    tube_inradius = std::min(tube_inradius, dem::distance_to_segment(s[0], s[1], tube));
  }
  ASSERT_NEAR(tube_inradius, 0.02, 2e-5);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 x = p.position(i);
    ASSERT_TRUE(dem::inside_segments(x, setup.domain)) << "particle " << p.id[i];
    EXPECT_GE(norm(x - tube), tube_inradius + p.radius[i] - tolerance) << "particle " << p.id[i];
    for (const auto& s : setup.walls.segments) {
      const double gap =
          dem::distance_to_segment(setup.walls.vertices[s[0]], setup.walls.vertices[s[1]], x);
      ASSERT_GE(gap, p.radius[i] - tolerance) << "particle " << p.id[i];
    }
  }

  // No two particles overlap by more than 1% of d (cell search over 2 mm columns).
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return p.x[0][a] < p.x[0][b]; });
  double deepest = 0;
  for (std::size_t a = 0; a < order.size(); ++a) {
    for (std::size_t b = a + 1; b < order.size(); ++b) {
      const std::size_t i = order[a], j = order[b];
      if (p.x[0][j] - p.x[0][i] > 2 * d) break;
      const double dist = norm(p.position(i) - p.position(j));
      deepest = std::max(deepest, p.radius[i] + p.radius[j] - dist);
    }
  }
  EXPECT_LT(deepest, tolerance);

  // Depth: mean over 10 mm columns of the highest particle top. The packed area fraction
  // N pi r^2 / (W H - A_tube) must lie between a loose frictional packing of disks (0.78) and
  // the densest random packing (0.88; random close packing of disks is about 0.82-0.84,
  // Berryman 1983); DESIGN.md's 115 mm is an area fraction of about 0.85.
  const double width = 0.15;
  std::vector<double> top(15, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto c = std::min<std::size_t>(14, static_cast<std::size_t>(p.x[0][i] / 0.01));
    top[c] = std::max(top[c], p.x[1][i] + p.radius[i]);
  }
  double depth = 0;
  for (double t : top) depth += t / 15;
  const double solids = 17100 * std::numbers::pi * 0.25 * d * d;
  const double fraction = solids / (width * depth - std::numbers::pi * 0.02 * 0.02);
  RecordProperty("bed_depth_mm", std::to_string(depth * 1e3));
  RecordProperty("area_fraction", std::to_string(fraction));
  EXPECT_GT(fraction, 0.78) << "bed depth " << depth;
  EXPECT_LT(fraction, 0.88) << "bed depth " << depth;
}

}  // namespace
}  // namespace ember::app
