// Verification of the energy equation (energy.hpp, Eq. 23) without flow: steady conduction with
// a uniform heat source Q between two walls at T_0, T = T_0 + Q x (L - x) / (2 k) (Incropera
// Sec. 3.5), on 20 x 8 quadrilaterals; the wall heat flux per face adds up to the heat
// generated, half through each wall; an adiabatic side carries none. Then the void fraction:
// with alpha uniform the source Q_fp is per volume of the cell (not of gas), so T - T_0 scales
// as 1/alpha.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "cfd/energy.hpp"
#include "cfd/simplec.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::cfd {
namespace {

constexpr double kLength = 0.2, kHeight = 0.1, kQ = 5e4, kConductivity = 0.5, kT0 = 300.0;

double exact(double x) { return kT0 + kQ * x * (kLength - x) / (2.0 * kConductivity); }

struct Result {
  double max_error = 0.0, left = 0.0, right = 0.0, sides = 0.0;
};

Result conduct(double alpha) {
  mesh::Mesh m = mesh::make_rectangle_mesh(20, 8, kLength, kHeight);
  const FluidProperties fluid{1.2, 1.8e-5};
  FlowSolver flow(m, fluid,
                  {{"left", "no_slip_wall"},
                   {"right", "no_slip_wall"},
                   {"top", "no_slip_wall"},
                   {"bottom", "no_slip_wall"}});
  for (double& a : flow.void_fraction()) a = alpha;
  flow.initialise_flux();  // u = 0: no convection
  EnergySolver energy(m, fluid, {1000.0, kConductivity, 0.85},
                      {{"left", "fixed_temperature", kT0},
                       {"right", "fixed_temperature", kT0},
                       {"top", "adiabatic"},
                       {"bottom", "adiabatic"}});
  for (double& q : energy.heat_source()) q = kQ;
  energy.solve_steady(flow, nullptr, 1e-10, 20);
  Result r;
  for (int c = 0; c < m.n_cells(); ++c) {
    const double t = energy.temperature()[c];
    r.max_error =
        std::max(r.max_error, std::abs(kT0 + (t - kT0) * alpha - exact(m.cell_centres[c][0])));
  }
  const std::vector<double> q = energy.wall_heat_flux();
  const int ni = m.n_internal_faces();
  for (int f = ni; f < m.n_faces(); ++f) {
    const std::string& name = m.patches[m.patch_of_face(f)].name;
    (name == "left" ? r.left : name == "right" ? r.right : r.sides) += q[f - ni];
  }
  return r;
}

TEST(EnergyConduction, UniformSourceBetweenFixedTemperatureWalls) {
  const double generated = kQ * kLength * kHeight;  // W per m depth
  for (double alpha : {1.0, 0.5}) {
    const Result r = conduct(alpha);
    std::cout << "conduction alpha " << alpha << ": max |T - T_exact| " << r.max_error << " K of "
              << exact(0.5 * kLength) - kT0 << " K; wall heat left " << r.left << " right "
              << r.right << " W/m (exact " << -0.5 * generated << ")\n";
    // The quadratic is exact for the central two-point flux inside; the wall cells' one-sided
    // gradient is first order there, an error of Q h^2 / (8 k) in the profile.
    const double h = kLength / 20.0;
    EXPECT_LT(r.max_error, 1.01 * kQ * h * h / (8.0 * kConductivity));
    // Conservation: the heat generated leaves through the two walls, exactly.
    EXPECT_NEAR(r.left + r.right, -generated, 1e-8 * generated);
    EXPECT_NEAR(r.left, -0.5 * generated, 1e-6 * generated);
    EXPECT_NEAR(r.sides, 0.0, 1e-12 * generated);
  }
}

// Unsteady conduction through EnergySolver (implicit Euler, begin_time_step + iterate): the
// decaying mode T = T_0 + sin(pi x / L) exp(-a pi^2 t / L^2), a = k / (rho c alpha), between
// walls at T_0. Run with alpha 0.5: Eq. 23 has alpha on the storage and on the conduction
// alike, so the decay rate is that of alpha = 1 (a check that both carry it). The error at the
// end falls at first order in dt.
TEST(EnergyConduction, DecayingModeFirstOrderInTime) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(40, 1, kLength, kHeight / 8.0);
  const FluidProperties fluid{1.2, 1.8e-5};
  const double cp = 1000.0, diffusivity = kConductivity / (fluid.density * cp);
  const double rate = diffusivity * std::numbers::pi * std::numbers::pi / (kLength * kLength);
  const double end = 0.5 / rate;
  std::vector<double> error, steps;
  for (int n : {5, 10, 20}) {
    FlowSolver flow(m, fluid,
                    {{"left", "no_slip_wall"},
                     {"right", "no_slip_wall"},
                     {"top", "no_slip_wall"},
                     {"bottom", "no_slip_wall"}});
    for (double& a : flow.void_fraction()) a = 0.5;
    flow.initialise_flux();
    EnergySolver energy(m, fluid, {cp, kConductivity, 0.85},
                        {{"left", "fixed_temperature", kT0},
                         {"right", "fixed_temperature", kT0},
                         {"top", "adiabatic"},
                         {"bottom", "adiabatic"}});
    for (int c = 0; c < m.n_cells(); ++c) {
      energy.temperature()[c] = kT0 + std::sin(std::numbers::pi * m.cell_centres[c][0] / kLength);
    }
    const double dt = end / n;
    for (int step = 0; step < n; ++step) {
      energy.begin_time_step();
      energy.iterate(flow, nullptr, dt);
    }
    double worst = 0.0;
    for (int c = 0; c < m.n_cells(); ++c) {
      const double t_exact =
          kT0 + std::sin(std::numbers::pi * m.cell_centres[c][0] / kLength) * std::exp(-0.5);
      worst = std::max(worst, std::abs(energy.temperature()[c] - t_exact));
    }
    error.push_back(worst / std::exp(-0.5));
    steps.push_back(dt);
  }
  const double order = std::log(error[0] / error[2]) / std::log(steps[0] / steps[2]);
  std::cout << "unsteady conduction: relative errors " << error[0] << ", " << error[1] << ", "
            << error[2] << "; order in time " << order << "\n";
  EXPECT_NEAR(order, 1.0, 0.15);
}

}  // namespace
}  // namespace ember::cfd
