// Lid-driven cavity at Re = 100 and 1000 against Ghia, Ghia & Shin, J. Comput. Phys. 48:387-411
// (1982), Tables I and II (copied into data/ from the project's reference folder).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "cfd/simplec.hpp"
#include "cfd_test_util.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::cfd {
namespace {

using testing::data_dir;
using testing::read_csv;

// Linear interpolation of (x_i, y_i), x increasing, at x.
double interpolate_at(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  auto it = std::upper_bound(xs.begin(), xs.end(), x);
  if (it == xs.begin()) return ys.front();
  if (it == xs.end()) return ys.back();
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

// Largest deviation from Ghia's centre lines, in units of the lid speed.
double cavity_deviation(int n, double reynolds, int ghia_column, int max_iterations) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(n, n, 1.0, 1.0);
  const double lid = 1.0;
  std::vector<FlowBoundarySpec> specs{{"bottom", "no_slip_wall"},
                                      {"right", "no_slip_wall"},
                                      {"top", "no_slip_wall", Vec3{{lid, 0.0, 0.0}}},
                                      {"left", "no_slip_wall"}};
  FlowSettings settings;
  settings.velocity_relaxation = 0.9;
  settings.non_orthogonal_correctors = 0;  // orthogonal quadrilaterals
  // The fastest pair measured on this case (docs/cfd.md): Jacobi-BiCGSTAB needs 2-3 iterations
  // on the relaxed momentum equations, and the pressure matrix is factorised directly.
  settings.momentum_solver = {"bicgstab_diagonal", 1e-8, 1000};
  settings.pressure_solver = {"direct_ldlt", 1e-10, 1};
  FlowSolver solver(m, {1.0, lid * 1.0 / reynolds}, specs, settings);
  solver.initialise_flux();
  const int iterations = solver.solve_steady(reynolds > 500 ? 1e-6 : 1e-7, max_iterations);

  // The centre lines x = 0.5 and y = 0.5 are cell faces for even n: average the two cells.
  std::vector<double> yc(n), u_line(n), xc(n), v_line(n);
  for (int j = 0; j < n; ++j) {
    const int left = j * n + n / 2 - 1;
    const int right = left + 1;
    yc[j] = m.cell_centres[left][1];
    u_line[j] = 0.5 * (solver.velocity()[left][0] + solver.velocity()[right][0]);
  }
  for (int i = 0; i < n; ++i) {
    const int below = (n / 2 - 1) * n + i;
    const int above = below + n;
    xc[i] = m.cell_centres[below][0];
    v_line[i] = 0.5 * (solver.velocity()[below][1] + solver.velocity()[above][1]);
  }
  double worst = 0.0;
  for (const auto& row : read_csv(data_dir / "ghia1982_u_vertical_centreline.csv")) {
    if (row[0] <= 0.0 || row[0] >= 1.0) continue;  // the walls: boundary values
    const double d = std::abs(interpolate_at(yc, u_line, row[0]) - row[ghia_column]);
    worst = std::max(worst, d / lid);
  }
  for (const auto& row : read_csv(data_dir / "ghia1982_v_horizontal_centreline.csv")) {
    if (row[0] <= 0.0 || row[0] >= 1.0) continue;
    const double d = std::abs(interpolate_at(xc, v_line, row[0]) - row[ghia_column]);
    worst = std::max(worst, d / lid);
  }
  std::cout << "cavity Re " << reynolds << " on " << n << "x" << n << ": " << iterations
            << " iterations, largest deviation from Ghia et al. " << worst << " of the lid speed\n";
  return worst;
}

TEST(LidDrivenCavity, Re100MatchesGhiaWithinTwoPercent) {
  EXPECT_LT(cavity_deviation(64, 100.0, 1, 3000), 0.02);
}

// Re = 1000 has thinner wall layers: 64x64 gives 1.96%, too close to the bound, 80x80 gives
// 1.26% in about 500 iterations.
TEST(LidDrivenCavity, Re1000MatchesGhiaWithinTwoPercent) {
  EXPECT_LT(cavity_deviation(80, 1000.0, 3, 5000), 0.02);
}

}  // namespace
}  // namespace ember::cfd
