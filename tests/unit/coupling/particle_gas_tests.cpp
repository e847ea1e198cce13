// One particle and a gas that does not change (the coupling's per-particle terms, through the
// DEM's external force and heat rate held over each step).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "cfd/gradient.hpp"
#include "coupling/drag/di_felice.hpp"
#include "coupling/models.hpp"
#include "coupling/nusselt/ranz_marshall.hpp"
#include "dem/dem_solver.hpp"
#include "dem/insertion.hpp"

namespace ember::coupling {
namespace {

constexpr double kRhoGas = 1.225, kMu = 1.72e-5, kGasK = 0.0242, kGasCp = 1006;  // Table 1
constexpr double kD = 1e-3, kRhoP = 2600, kCp = 800, kG = 9.81;

dem::DemSolver one_particle(double dt, Vec2 gravity) {
  dem::ParticleStore2 p;
  const double m = dem::sphere_mass(0.5 * kD, kRhoP);
  p.add(0, {{0, 0}}, 0.5 * kD, m, dem::sphere_inertia(m, 0.5 * kD), m * kCp, 273);
  dem::DemSettings s;
  s.time_step = dt;
  s.skin = 0.25e-3;
  s.cell_size = 1.5e-3;
  s.gravity = gravity;
  s.particle_conductivity = s.wall_conductivity = 0.77;
  dem::ContactParameters c;
  c.normal_stiffness = 1e4;
  c.restitution = 0.9;
  return dem::DemSolver(s, dem::LinearSpringDashpot(c), dem::WallSet{}, std::move(p));
}

// The registries: names as in the case file, unknown names listed.
TEST(CouplingModels, RegistriesFindByNameAndListTheValidOnes) {
  EXPECT_EQ(drag_model("di_felice").force, &DiFelice::force);
  EXPECT_EQ(nusselt_model("ranz_marshall").nusselt, &RanzMarshall::nusselt);
  try {
    (void)drag_model("ergun");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "unknown drag model 'ergun'; allowed: di_felice");
  }
}

// Eq. 27 at its branches: Stokes below Re 1, Dallavalle's form above.
TEST(DiFelice, DragCoefficientAndExponent) {
  EXPECT_DOUBLE_EQ(DiFelice::drag_coefficient(0.5), 48.0);
  EXPECT_NEAR(DiFelice::drag_coefficient(100), std::pow(0.63 + 0.48, 2), 1e-12);
  EXPECT_NEAR(DiFelice::exponent(std::pow(10.0, 1.5)), 3.05, 1e-12);  // the dip of Eq. 26
  EXPECT_NEAR(DiFelice::exponent(1e6), 3.7, 2e-3);
}

// A particle settling in still gas (alpha_f = 1) reaches the terminal velocity where drag
// balances weight less buoyancy (Eq. 29, acting against gravity): F_d(v_t) = (rho_p - rho_f) V g,
// solved here by bisection on the same law; the DEM integration must arrive there to 1%.
TEST(DiFelice, SettlingParticleReachesTerminalVelocity) {
  const double volume = std::numbers::pi * kD * kD * kD / 6;
  const double net_weight = (kRhoP - kRhoGas) * volume * kG;
  double lo = 0, hi = 50;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (DiFelice::force({{0, mid}}, 1.0, kD, kRhoGas, kMu)[1] < net_weight ? lo : hi) = mid;
  }
  const double v_terminal = 0.5 * (lo + hi);
  dem::DemSolver s = one_particle(1e-4, {{0, -kG}});
  for (int k = 0; k < 40000; ++k) {  // 4 s: many relaxation times v_t / g
    auto& p = s.particles();
    const Vec2 slip{{-p.v[0][0], -p.v[1][0]}};  // still gas
    const Vec2 drag = DiFelice::force(slip, 1.0, kD, kRhoGas, kMu);
    p.external_force[0][0] = drag[0];
    p.external_force[1][0] = drag[1] + kRhoGas * volume * kG;  // Eq. 29, upwards
    p.x[1][0] = 0;  // only the velocity matters: keep the particle on the (wall-less) grid
    s.step();
  }
  EXPECT_NEAR(-s.particles().v[1][0], v_terminal, 0.01 * v_terminal);
  // For scale: a 1 mm glass bead falls at about 7-8 m/s in air.
  EXPECT_GT(v_terminal, 6.0);
  EXPECT_LT(v_terminal, 9.0);
}

// A particle held in a uniform stream heats as a lumped capacitance with the Ranz-Marshall
// coefficient: T_f - T = (T_f - T_0) exp(-t / tau), tau = m c_p / (Nu pi d k_f) (Eq. 31-32).
TEST(RanzMarshall, HeldParticleHeatsAsLumpedCapacitance) {
  const double u = 1.2, t_gas = 373, t0 = 273;
  const double re = kRhoGas * kD * u / kMu;
  const double nu = RanzMarshall::nusselt(re, kMu * kGasCp / kGasK);
  const double m = dem::sphere_mass(0.5 * kD, kRhoP);
  const double tau = m * kCp / (nu * std::numbers::pi * kD * kGasK);
  const double dt = tau / 4000;
  dem::DemSolver s = one_particle(dt, {});
  s.frozen.assign(1, 1);
  for (int k = 0; k < 4000; ++k) {
    auto& p = s.particles();
    p.external_heat_rate[0] = RanzMarshall::heat_rate(nu, kD, kGasK, t_gas, p.temperature[0]);
    s.step();
  }
  const double left = (t_gas - s.particles().temperature[0]) / (t_gas - t0);
  EXPECT_NEAR(left, std::exp(-1.0), 0.01 * std::exp(-1.0));
}

}  // namespace
}  // namespace ember::coupling

#include <random>

#include "coupling/exchange.hpp"
#include "mesh/gmsh_reader.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling {
namespace {

// Newton's third law and the heat balance of Eqs. 30 and 33: for a random bed in a non-uniform
// gas, the sum over particles of drag + buoyancy equals minus the sum over cells of the gas
// source (explicit - implicit u_cell) times the cell volume, and the heat into the particles
// equals minus the heat source of the gas, both to round-off.
TEST(Exchange, MomentumAndHeatBalanceToRoundOff) {
  const auto mesh = mesh::make_rectangle_mesh(10, 20, 0.05, 0.1);
  const CellLocator locator(mesh, 1.25e-3);
  const auto nc = static_cast<std::size_t>(mesh.n_cells());
  std::vector<Vec2> u(nc);
  std::vector<double> temperature(nc), alpha(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const Vec3& x = mesh.cell_centres[c];
    u[c] = {{0.3 * std::sin(40 * x[1]), 1.2 + 0.5 * std::cos(60 * x[0])}};
    temperature[c] = 300 + 500 * x[1];
    alpha[c] = 0.45 + 0.5 * x[0] / 0.05;
  }
  dem::ParticleStore2 p;
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(0.001, 0.049), uy(0.001, 0.099), uv(-0.5, 0.5);
  const double m = dem::sphere_mass(0.5 * kD, kRhoP);
  for (int k = 0; k < 1500; ++k) {
    p.add(k, {{ux(rng), uy(rng)}}, 0.5 * kD, m, dem::sphere_inertia(m, 0.5 * kD), m * kCp, 273);
    p.v[0].back() = uv(rng);
    p.v[1].back() = uv(rng);
  }
  // Particles straddle cells (1 mm beads, 5 mm cells): their reactions are shared out.
  VoidFraction vf(mesh, locator, {kD, 0.3, 16});
  vf.compute(p);
  for (const bool linear : {false, true}) {
    GasSlopes slopes;
    if (linear) {
      const cfd::LeastSquaresGradient gradients(
          mesh, std::vector<char>(static_cast<std::size_t>(mesh.n_boundary_faces()), 0));
      for (const Vec2& v : u) {
        slopes.ux.push_back(v[0]);
        slopes.uy.push_back(v[1]);
      }
      slopes.slope_ux.fit(mesh, gradients, slopes.ux);
      slopes.slope_uy.fit(mesh, gradients, slopes.uy);
      slopes.slope_alpha.fit(mesh, gradients, alpha);
      slopes.slope_temperature.fit(mesh, gradients, temperature);
    }
    ExchangeSources sources;
    exchange(mesh, vf.shares(), ExchangeModels{}, GasProperties{}, {{0, -kG}}, kD, u, temperature,
             alpha, u, p, sources, linear ? &slopes : nullptr);
    Vec2 on_particles{}, on_gas{};
    double heat_particles = 0, heat_gas = 0, scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      on_particles += Vec2{{p.external_force[0][i], p.external_force[1][i]}};
      heat_particles += p.external_heat_rate[i];
      scale += std::abs(p.external_force[1][i]);
    }
    for (std::size_t c = 0; c < nc; ++c) {
      const double volume = mesh.cell_volumes[c] * kD;
      on_gas += volume * (sources.momentum_explicit[c] - sources.momentum_implicit[c] * u[c]);
      heat_gas += volume * sources.heat[c];
    }
    EXPECT_NEAR(on_particles[0], -on_gas[0], 1e-12 * scale);
    EXPECT_NEAR(on_particles[1], -on_gas[1], 1e-12 * scale);
    EXPECT_NEAR(heat_particles, -heat_gas, 1e-12 * std::abs(heat_particles));
    EXPECT_GT(std::abs(heat_particles), 0.0);
  }
}

// The linear view of the gas (coupling.gas_at_particle: linear) carries a linear field to the
// particle exactly, where the cell values are off by the gradient times the distance to the
// cell centre: in u = (0.2 + 10 y, 1.0 + 20 x) m/s on the unstructured quick-bed mesh, a held
// particle's drag is the law's at the exact gas velocity of its centre (least-squares
// gradients are exact for linear fields, and the clip to the range of the cells around a cell's
// nodes leaves a linear field alone), for every particle.
TEST(Exchange, LinearViewCarriesALinearFieldToTheParticle) {
  const auto mesh =
      mesh::load_mesh(std::filesystem::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo");
  const CellLocator locator(mesh, 1.25e-3);
  const auto nc = static_cast<std::size_t>(mesh.n_cells());
  const auto exact = [](const Vec2& x) { return Vec2{{0.2 + 10 * x[1], 1.0 + 20 * x[0]}}; };
  std::vector<Vec2> u(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    u[c] = exact({{mesh.cell_centres[c][0], mesh.cell_centres[c][1]}});
  }
  const std::vector<double> temperature(nc, 300.0), alpha(nc, 0.8);
  dem::ParticleStore2 p;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ux(0.001, 0.059), uy(0.06, 0.199);  // above the tube
  const double m = dem::sphere_mass(0.5 * kD, kRhoP);
  for (int k = 0; k < 1000; ++k) {
    p.add(k, {{ux(rng), uy(rng)}}, 0.5 * kD, m, dem::sphere_inertia(m, 0.5 * kD), m * kCp, 273);
  }
  VoidFraction vf(mesh, locator, {kD, 0.3, 16});
  vf.compute(p);
  const cfd::LeastSquaresGradient gradients(
      mesh, std::vector<char>(static_cast<std::size_t>(mesh.n_boundary_faces()), 0));
  GasSlopes slopes;
  slopes.fit(mesh, gradients, u, alpha, temperature);
  const auto error_of = [&](const GasSlopes* s) {
    ExchangeSources sources;
    exchange(mesh, vf.shares(), ExchangeModels{}, GasProperties{}, {{0, 0}}, kD, u, temperature,
             alpha, u, p, sources, s);
    std::vector<double> error;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 f = ExchangeModels{}.drag->force(exact(p.position(i)), 0.8, kD, 1.225, 1.72e-5);
      error.push_back(std::hypot(p.external_force[0][i] - f[0], p.external_force[1][i] - f[1]) /
                      norm(f));
    }
    return error;
  };
  const std::vector<double> linear = error_of(&slopes), shares = error_of(nullptr);
  int exact_count = 0;
  double worst_linear = 0, worst_shares = 0, mean_shares = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    exact_count += linear[i] < 1e-12;
    worst_linear = std::max(worst_linear, linear[i]);
    worst_shares = std::max(worst_shares, shares[i]);
    mean_shares += shares[i] / static_cast<double>(p.size());
  }
  std::printf(
      "linear view: %d of %zu particles exact, worst relative error %.3g; cell values: "
      "mean %.3g, worst %.3g\n",
      exact_count, p.size(), worst_linear, mean_shares, worst_shares);
  EXPECT_EQ(exact_count, 1000);           // the vertex-based clip leaves a linear field alone
  EXPECT_GT(mean_shares, 1e-3);           // the cell values are off (cells of 3 mm here)
  EXPECT_LE(worst_linear, worst_shares);  // a clipped one is no worse than the cell value
}

}  // namespace
}  // namespace ember::coupling
