// Void fraction, Eq. 20 in 2D (cell volume = area x d_p).
#include <gtest/gtest.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <thread>
#include <utility>

#include "coupling/void_fraction.hpp"
#include "dem/insertion.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling {
namespace {

dem::ParticleStore2 particles_at(const std::vector<Vec2>& centres, double r) {
  dem::ParticleStore2 p;
  const double m = dem::sphere_mass(r, 2600);
  for (std::size_t k = 0; k < centres.size(); ++k) {
    p.add(static_cast<std::int64_t>(k), centres[k], r, m, dem::sphere_inertia(m, r), m * 800, 273);
  }
  return p;
}

// `count` particle centres at random (seed) inside the mesh's cells below height y_max.
std::vector<Vec2> random_centres(const CellLocator& locator, std::size_t count, unsigned seed,
                                 double y_max) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 0.06), uy(0.0, y_max);
  std::vector<Vec2> centres;
  while (centres.size() < count) {
    const Vec2 c{{ux(rng), uy(rng)}};
    if (locator.locate(c) >= 0) centres.push_back(c);
  }
  return centres;
}

// The particles' volume is conserved exactly: the sum over cells of solids volume equals the
// particles' total volume, for a random bed on the unstructured quick-bed mesh (cells of 1-3 mm
// around 1 mm particles, many straddling several cells, some pressed against walls).
TEST(VoidFraction, ConservesParticleVolume) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  const auto p = particles_at(random_centres(locator, 2000, 9, 0.1), 0.5e-3);
  VoidFraction vf(mesh, locator, {1e-3, 0.3, 16});
  vf.compute(p);
  double total = 0;
  for (double v : vf.solids_volume()) total += v;
  const double expected = 2000 * 4.0 / 3.0 * std::numbers::pi * 0.125e-9;
  EXPECT_NEAR(total, expected, 1e-12 * expected);
  EXPECT_EQ(vf.particles_outside(), 0U);
}

// The particles are shared out to the cells on threads, in contiguous ranges joined in
// particle order: 1, 2 and 3 threads give the same shares and void fractions, bit for bit, on a
// bed above the 2,048 particles from which the loop runs threaded.
TEST(VoidFraction, SameBitsOnAnyThreadCount) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  const auto p = particles_at(random_centres(locator, 5000, 21, 0.2), 0.5e-3);
  const int threads = omp_get_max_threads();
  std::vector<VoidFraction> runs;
  for (int t : {1, 2, 3}) {
    omp_set_num_threads(t);
    runs.emplace_back(mesh, locator, VoidFractionSettings{1e-3, 0.3, 16});
    runs.back().compute(p);
  }
  omp_set_num_threads(threads);
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].shares().offsets, runs[0].shares().offsets);
    EXPECT_EQ(runs[k].shares().cells, runs[0].shares().cells);
    EXPECT_EQ(runs[k].shares().weights, runs[0].shares().weights);
    EXPECT_EQ(runs[k].void_fraction(), runs[0].void_fraction());
  }
  EXPECT_GT(runs[0].shares().cells.size(), p.size());  // some particles straddle cells
}

// compute() in its parts, as the coupled step runs it: one thread begins and works, a second
// joins after a delay (at once, part-way, or when all is taken); finish() waits for the
// second's last block. The shares and void fractions are compute()'s, bit for bit, wherever
// the join falls.
TEST(VoidFraction, ThreadJoiningLateGivesTheSameBits) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  const auto p = particles_at(random_centres(locator, 9000, 31, 0.2), 0.5e-3);
  VoidFraction reference(mesh, locator, {1e-3, 0.3, 16, 2e-3});
  reference.compute(p);
  for (int delay_us : {0, 200, 1000, 20000}) {
    VoidFraction vf(mesh, locator, {1e-3, 0.3, 16, 2e-3});
    vf.begin(p);
    std::thread late([&] {
      std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
      vf.share_work();
    });
    vf.share_work();
    vf.finish();
    late.join();
    EXPECT_EQ(vf.shares().offsets, reference.shares().offsets) << delay_us;
    EXPECT_EQ(vf.shares().cells, reference.shares().cells) << delay_us;
    EXPECT_EQ(vf.shares().weights, reference.shares().weights) << delay_us;
    EXPECT_EQ(vf.void_fraction(), reference.void_fraction()) << delay_us;
  }
}

// A square lattice of spheres of diameter d at spacing s, four periods per 5 mm cell and
// shifted so that particles straddle the cell edges: every interior cell holds the same share of
// solids, (pi d^3 / 6) / (s^2 d) = pi d^2 / (6 s^2), and the sampled shares must reproduce it.
TEST(VoidFraction, UniformLatticeGivesItsSolidsFraction) {
  const auto mesh = mesh::make_rectangle_mesh(8, 8, 0.04, 0.04);
  const CellLocator locator(mesh, 1.25e-3);
  const double d = 1e-3, s = 1.25e-3, shift = 0.3e-3;
  std::vector<Vec2> centres;
  for (int i = 0; i < 32; ++i) {
    for (int j = 0; j < 32; ++j)
      centres.push_back({{(i + 0.5) * s + shift, (j + 0.5) * s + shift}});
  }
  const double expected = std::numbers::pi * d * d / (6 * s * s);
  for (const auto& [points, tolerance] : {std::pair{16, 0.03}, std::pair{64, 0.01}}) {
    VoidFraction vf(mesh, locator, {d, 0.3, points});
    vf.compute(particles_at(centres, 0.5 * d));
    for (int c = 0; c < mesh.n_cells(); ++c) {
      const int ci = c % 8, cj = c / 8;
      if (ci == 0 || cj == 0 || ci == 7 || cj == 7) continue;  // the lattice ends there
      EXPECT_NEAR(1.0 - vf.void_fraction()[static_cast<std::size_t>(c)], expected,
                  tolerance * expected)
          << points << " points, cell " << c;
    }
  }
}

// The lower bound: cells much smaller than a particle get more solids than their volume
// (a negative void fraction); they are held at the bound (the drag correlations need
// alpha_f > 0), and the others keep their value.
TEST(VoidFraction, BoundedBelow) {
  const auto mesh = mesh::make_rectangle_mesh(8, 8, 2e-3, 2e-3);
  const CellLocator locator(mesh, 1e-3);
  VoidFraction vf(mesh, locator, {1e-3, 0.35, 16});
  vf.compute(particles_at({{{1e-3, 1e-3}}}, 0.5e-3));
  int bounded = 0;
  for (int c = 0; c < mesh.n_cells(); ++c) {
    const double alpha = vf.void_fraction()[static_cast<std::size_t>(c)];
    const double raw = vf.unbounded_void_fraction(c);
    EXPECT_EQ(alpha, std::max(0.35, raw));
    bounded += raw < 0.35;
  }
  EXPECT_GT(bounded, 0);
}

}  // namespace
}  // namespace ember::coupling
