// Verification of the coupled CFD-DEM solver (coupled_solver.hpp, issue 4) against analytic
// results: a particle settling at the terminal velocity of the drag law, a held particle
// heating as a lumped capacitance, a packed bed against Ergun, a fluidization curve (the bed's
// weight carried by the gas above u_mf), and the exchange and energy balances.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "coupling/coupled_solver.hpp"
#include "coupling/nusselt/ranz_marshall.hpp"
#include "coupling_test_util.hpp"
#include "dem/dem_solver.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling {
namespace {

using namespace ember::coupling::testing;

CouplingSettings coupling_settings(Vec2 gravity, int dem_steps = 10) {
  CouplingSettings s;
  s.dem_steps = dem_steps;
  s.void_fraction = {kD, 0.3, 16};
  s.gravity = gravity;
  return s;
}

// ---- 1. settling ---------------------------------------------------------------------------

// One particle released from rest in still air falls at the speed where the Di Felice drag
// (Eqs. 24-28) and the buoyancy (Eq. 29) carry its weight: F_d(v_t) = (rho_p - rho_f) V g,
// solved by bisection at the void fraction of the particle's cell as the solver bounds it
// (about 1 - 2e-5 in these 0.1 x 0.3 m cells). The column is one cell wide with a closed bottom, so
// the gas has no room to flow: the particle's reaction (Eq. 30) is taken by the pressure, and the
// check is on the slip u_gas - v the law sees, to 1%.
TEST(CoupledSettling, SingleParticleReachesTheDiFeliceTerminalVelocity) {
  const double width = 0.1, height = 30;
  const mesh::Mesh mesh = mesh::make_rectangle_mesh(1, 100, width, height);
  dem::ParticleStore2 p;
  add_glass(p, {{0.5 * width, height - 0.5}});
  const Vec2 gravity{{0, -kG}};
  dem::DemSolver dem(dem_settings(1e-4, gravity, 0.05, 0.02), contact_law(1e3), box_walls(mesh),
                     std::move(p));
  GasPhase gas =
      make_gas({{"bottom", "wall"}, {"right", "slip"}, {"top", "outlet"}, {"left", "slip"}}, 273);
  gas.energy = false;
  CoupledSolver s(mesh, dem, gas, coupling_settings(gravity));
  const int steps = 3000;  // 3 s: the speed is within 0.1% of v_t after about 2.5 s
  for (int k = 0; k < steps; ++k) s.step();
  const auto& q = s.dem().particles();
  const Vec2 x = q.position(0);
  const int cell = s.locator().locate(x);
  ASSERT_GE(cell, 0);
  const double alpha = s.void_fraction().void_fraction()[static_cast<std::size_t>(cell)];
  const double v_terminal = di_felice_terminal_velocity(alpha);
  const double gas_v = s.particle_gas_velocity()[static_cast<std::size_t>(cell)][1];
  const double slip = gas_v - q.v[1][0];
  std::cout << "settling: fell " << height - 0.5 - x[1] << " m in " << s.time()
            << " s; v = " << q.v[1][0] << " m/s, gas in its cell as the particle sees it " << gas_v
            << " m/s (SIMPLEC's cell velocity "
            << s.flow().velocity()[static_cast<std::size_t>(cell)][1] << "), slip " << slip
            << " m/s; Di Felice v_t at alpha " << alpha << ": " << v_terminal
            << " m/s (slip / v_t - 1 = " << slip / v_terminal - 1 << ")\n";
  EXPECT_NEAR(slip, v_terminal, 0.01 * v_terminal);
  // The gas is still: the particle itself falls at v_t.
  EXPECT_NEAR(-q.v[1][0], v_terminal, 0.01 * v_terminal);
  EXPECT_NEAR(q.v[0][0], 0.0, 1e-9);
}

// ---- 2. lumped heating ---------------------------------------------------------------------

// A particle held in a uniform stream of hot air heats as a lumped capacitance with the
// Ranz-Marshall coefficient (Eqs. 31-32): T = T_g + (T_0 - T_g) exp(-t / tau),
// tau = m c_p / (Nu pi d k_f), Nu = 2 + 0.6 Re^1/2 Pr^1/3 with Re = rho d alpha |u| / mu of
// Eq. 28, which for the interstitial u = U / alpha of the cell is rho d U / mu. The cell is 1 m
// wide: the air through it carries 3000 times the particle's conductance, so the gas stays at
// T_g to 0.05 K. Checked at t = tau / 2, tau and 2 tau, to 1% of exp(-t / tau).
TEST(CoupledHeating, HeldParticleInAStreamHeatsAsALumpedCapacitance) {
  const double u = 1.2, t_gas = 373, t0 = 273;
  const mesh::Mesh mesh = mesh::make_rectangle_mesh(1, 3, 1.0, 0.6);
  dem::ParticleStore2 p;
  add_glass(p, {{0.5, 0.3}}, t0);
  const double re = kRhoGas * kD * u / kMu;
  const double nu = RanzMarshall::nusselt(re, kMu * kGasCp / kGasK);
  const double heat_capacity = p.heat_capacity[0];
  const double tau = heat_capacity / (nu * std::numbers::pi * kD * kGasK);
  dem::DemSolver dem(dem_settings(2e-4, {}, 0.05, 0.01), contact_law(1e3), box_walls(mesh),
                     std::move(p));
  dem.frozen.assign(1, 1);
  GasPhase gas = make_gas(
      {{"bottom", "inlet", u, t_gas}, {"right", "slip"}, {"top", "outlet"}, {"left", "slip"}},
      t_gas);
  gas.gravity = false;
  CoupledSolver s(mesh, dem, gas, coupling_settings({}));
  const double dt = s.time_step();
  int step = 0;
  double worst_gas = 0;
  for (double fraction : {0.5, 1.0, 2.0}) {
    const int until = static_cast<int>(std::lround(fraction * tau / dt));
    for (; step < until; ++step) {
      s.step();
      for (double t : s.gas_temperature()) worst_gas = std::max(worst_gas, std::abs(t - t_gas));
    }
    const double t = step * dt;
    const double left = (t_gas - s.dem().particles().temperature[0]) / (t_gas - t0);
    const double exact = std::exp(-t / tau);
    std::cout << "lumped heating at t = " << t << " s (tau " << tau << " s): (T_g - T)/(T_g - T_0) "
              << left << ", exact " << exact << " (ratio - 1 = " << left / exact - 1
              << "); gas off T_g by at most " << worst_gas << " K\n";
    EXPECT_NEAR(left, exact, 0.01 * exact);
  }
  EXPECT_LT(worst_gas, 0.05);
}

// Step 1 (the void fraction) is done at the end of the previous step, beside the gas
// (coupled_solver.hpp): a particle moved from outside between two steps must still be found
// where it now is. A held bead in the bottom cell of a column of three is moved to the top
// cell; the next exchange puts its drag coefficient there and nowhere else, and after the step
// the void fraction is that of the bead's new place.
TEST(CoupledVoidFraction, FollowsAParticleMovedBetweenSteps) {
  const mesh::Mesh mesh = mesh::make_rectangle_mesh(1, 3, 0.01, 0.03);
  dem::ParticleStore2 p;
  add_glass(p, {{0.005, 0.005}});
  dem::DemSolver dem(dem_settings(2e-4, {}, 0.05, 0.01), contact_law(1e3), box_walls(mesh),
                     std::move(p));
  dem.frozen.assign(1, 1);
  GasPhase gas = make_gas(
      {{"bottom", "inlet", 0.5, 273}, {"right", "slip"}, {"top", "outlet"}, {"left", "slip"}}, 273);
  gas.gravity = false;
  gas.energy = false;
  CoupledSolver s(mesh, dem, gas, coupling_settings({}));
  s.step();
  const int bottom = s.locator().locate({{0.005, 0.005}});
  const int top = s.locator().locate({{0.005, 0.025}});
  ASSERT_GE(bottom, 0);
  ASSERT_GE(top, 0);
  EXPECT_GT(s.sources().momentum_implicit[static_cast<std::size_t>(bottom)], 0.0);
  s.dem().particles().x[1][0] = 0.025;
  s.step();
  EXPECT_EQ(s.sources().momentum_implicit[static_cast<std::size_t>(bottom)], 0.0);
  EXPECT_GT(s.sources().momentum_implicit[static_cast<std::size_t>(top)], 0.0);
  EXPECT_LT(s.void_fraction().void_fraction()[static_cast<std::size_t>(top)], 1.0);
  EXPECT_EQ(s.void_fraction().void_fraction()[static_cast<std::size_t>(bottom)], 1.0);
}

// The heat reaches the gas explicitly (the first law then holds to round-off), stable while a
// cell's gas needs more than a step to reach its particles' temperature: K dt / (alpha rho_f
// c_f) < 1 (coupled_solver.cpp). A bead held in a cell of 1.5 d at the paper's gas step of
// 5e-5 s: the number is 0.075 with air's c_f (1006 J/kg/K), so with c_f = 2 J/kg/K it is about
// 3.7, and the first step is a RunError that names the number, not a gas driven past the bead.
TEST(CoupledHeating, ExplicitExchangePastItsStepNumberIsARunError) {
  const mesh::Mesh mesh = mesh::make_rectangle_mesh(1, 3, 1.5e-3, 4.5e-3);
  dem::ParticleStore2 p;
  add_glass(p, {{0.75e-3, 2.25e-3}}, 273);
  dem::DemSolver dem(dem_settings(5e-6, {}, 1.5e-3, 1e-4), contact_law(1e3), box_walls(mesh),
                     std::move(p));
  dem.frozen.assign(1, 1);
  GasPhase gas = make_gas(
      {{"bottom", "inlet", 1.2, 373}, {"right", "slip"}, {"top", "outlet"}, {"left", "slip"}}, 373);
  gas.gravity = false;
  gas.gas.heat_capacity = 2;
  CoupledSolver s(mesh, dem, gas, coupling_settings({}));
  try {
    s.step();
    FAIL() << "no error; heat exchange number " << s.heat_exchange_number();
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("heat exchange number"), std::string::npos) << e.what();
  }
}

// ---- 3, 4. packed and fluidized bed --------------------------------------------------------

// A bed of 468 particles, 24 rows of a touching hexagonal lattice 20 d wide, resting on a DEM
// distributor plate two cells above the gas inlet; the gas column is one cell wide (1D flow
// through the bed: no wall voidage, no bypass), slip side walls, outlet 18 cells above the
// plate. The bed's pressure drop is p at the centre of the first cell (below the plate, gas
// only) minus p at the outlet, less the hydrostatic rho_f g of the column between them: what
// the drag of Eq. 30 alone carries.
struct BedColumn {
  static constexpr int kWidthInDiameters = 20, kRows = 24;
  static constexpr double kWidth = kWidthInDiameters * kD;
  static constexpr double kRowSpacing = 0.8660254037844386 * kD;  // sqrt(3)/2 d
  static constexpr double kCellHeight = 4 * kRowSpacing;
  static constexpr double kPlate = 2 * kCellHeight;
  static constexpr double kHeight = kPlate + 18 * kCellHeight;

  mesh::Mesh mesh;
  std::shared_ptr<double> speed = std::make_shared<double>(0.0);
  std::unique_ptr<dem::DemSolver> dem;
  std::unique_ptr<CoupledSolver> solver;

  BedColumn(double u, bool frozen, double dem_time_step)
      : mesh(mesh::make_rectangle_mesh(1, 20, kWidth, kHeight)) {
    dem::WallSet walls;
    walls.vertices = {{{0, kPlate}}, {{kWidth, kPlate}}, {{kWidth, kHeight}}, {{0, kHeight}}};
    walls.add_wall({"plate"}, {{0, 1}});
    walls.add_wall({"right"}, {{1, 2}});
    walls.add_wall({"top"}, {{2, 3}});
    walls.add_wall({"left"}, {{3, 0}});
    walls.finalize();
    dem::ParticleStore2 p;
    add_hexagonal_bed(p, kWidthInDiameters, kRows, kPlate + 0.5 * kD);
    const Vec2 gravity{{0, -kG}};
    dem = std::make_unique<dem::DemSolver>(dem_settings(dem_time_step, gravity, 1.5e-3, 0.25e-3),
                                           contact_law(1e3), walls, std::move(p));
    if (frozen) dem->frozen.assign(dem->particles().size(), 1);
    GasPhase gas = make_gas(
        {{"bottom", "inlet", u, 273}, {"right", "slip"}, {"top", "outlet"}, {"left", "slip"}}, 273,
        speed);
    gas.energy = false;
    solver = std::make_unique<CoupledSolver>(mesh, *dem, gas, coupling_settings(gravity));
  }

  // Mean over the cells of the bottom row (below the plate: gas only; one cell here).
  [[nodiscard]] double pressure_drop() const {
    double sum = 0;
    int count = 0;
    for (int c = 0; c < mesh.n_cells(); ++c) {
      const double y = mesh.cell_centres[static_cast<std::size_t>(c)][1];
      if (y > kCellHeight) continue;
      sum += solver->flow().pressure()[static_cast<std::size_t>(c)] - kRhoGas * kG * (kHeight - y);
      ++count;
    }
    return sum / count;
  }
  // The bed's voidage in the 2D-slab sense of Eq. 20: 1 - solids volume / (W L d_p) with L from
  // the plate to the top of the highest particle.
  [[nodiscard]] double voidage() const {
    const auto& p = dem->particles();
    double top = 0;
    for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.x[1][i] + p.radius[i]);
    const double length = top - kPlate;
    return 1 - static_cast<double>(p.size()) * kParticleVolume / (kWidth * length * kD);
  }
  // Weight net of buoyancy over the cross-section W d_p [Pa].
  [[nodiscard]] double net_weight_pressure() const {
    return static_cast<double>(dem->particles().size()) * (kRhoP - kRhoGas) * kParticleVolume * kG /
           (kWidth * kD);
  }
  [[nodiscard]] double bed_length() const {
    const double e = voidage();
    return static_cast<double>(dem->particles().size()) * kParticleVolume / ((1 - e) * kWidth * kD);
  }
};

// A fixed (held) bed at U = 0.3 and 0.5 m/s (half and 0.8 of u_mf): its pressure drop against
// Ergun's equation (Ergun 1952) at the bed's own voidage (0.414, about the paper's 0.41), to 10%,
// and against the same bed under Di Felice's law (Eqs. 24-28, the solver's drag) if its voidage
// were uniform, n F_d(U / e) L, to 2%. Di Felice is not Ergun: at this voidage the law itself
// gives 0.906 of Ergun at 0.3 m/s and 0.924 at 0.5 m/s, so at 0.3 m/s the solver's figure sits
// at 0.90 of Ergun, on the edge of 10%, by the law alone; the Ergun check is made at 0.5 m/s,
// the 0.3 m/s ratio printed (docs/coupling.md).
TEST(CoupledPackedBed, PressureDropMatchesErgunBelowMinimumFluidization) {
  for (double u : {0.3, 0.5}) {
    BedColumn bed(u, true, 1e-4);
    double last = 0, change = 0;
    for (int k = 0; k < 400; ++k) {
      bed.solver->step();
      const double dp = bed.pressure_drop();
      change = std::abs(dp - last);
      last = dp;
    }
    const double e = bed.voidage(), length = bed.bed_length();
    const double ergun = ergun_gradient(e, u) * length;
    const double di_felice = di_felice_gradient(e, u) * length;
    std::cout << "packed bed: U " << u << " m/s, voidage " << e << ", L " << length << " m: dp "
              << last << " Pa (last change " << change << "), Ergun " << ergun << " Pa (ratio "
              << last / ergun << "), uniform Di Felice " << di_felice << " Pa (ratio "
              << last / di_felice << ")\n";
    EXPECT_LT(change, 1e-5 * last);  // steady
    EXPECT_NEAR(last, di_felice, 0.02 * di_felice);
    if (u > 0.4) {
      EXPECT_NEAR(last, ergun, 0.10 * ergun);
    }
  }
}

// The fluidization curve of the same bed, free now (contacts of Table 1, k_n 1e3 N/m with the
// DEM step at Eq. 36's limit). The pressure drop rises with U while the bed is fixed, then
// levels at the bed's weight net of buoyancy over its cross-section, N (rho_p - rho_f) V_p g /
// (W d_p): at each of 0.9, 1.0 and 1.1 m/s (1.4-1.7 u_mf; the mean of 0.8 s after 0.2 s to
// expand) to 3%. The bed bubbles, so a window's mean carries its fluctuation: over 0.4 s a
// change of round-off alone moved 1.1 m/s from 0.99 to 0.969 of the weight, the momentum's
// rate of change then 1.3% of it; over 0.8 s the three levels are 0.98-1.00. The u_mf the run finds
// (where the fixed-bed fit dp = a U + b U^2 meets the level) is within 10% of Ergun's at the bed's
// voidage (0.41). Newton's balance closes it: the drag on the particles (the gas's dp) plus what
// the plate and walls carry equals the weight plus the rate of momentum, to 1%, at every velocity.
// The gas column stays one cell wide: with 4 columns the gas channels through this 20 d bed and
// 3-10% of its weight rests on the plate (measured with this balance), a real effect of a bed so
// narrow, not of the coupling.
TEST(CoupledFluidization, PressureDropRisesThenLevelsAtTheBedWeight) {
  BedColumn bed(0.2, false, 2e-5);
  CoupledSolver& s = *bed.solver;
  const double voidage = bed.voidage(), weight = bed.net_weight_pressure();
  const double area = BedColumn::kWidth * kD;
  ASSERT_LE(s.dem().settings().time_step,
            dem::largest_stable_time_step(s.dem().particles().mass[0], 1e3));
  const double dt = s.time_step();
  const std::vector<double> fixed{0.2, 0.35, 0.5}, fluidized{0.9, 1.0, 1.1};
  std::vector<double> speeds = fixed, drops;
  speeds.insert(speeds.end(), fluidized.begin(), fluidized.end());
  for (double u : speeds) {
    *bed.speed = u;
    const bool is_fixed = u < 0.6;
    // Fixed: the gas settles in a few ms. Fluidized: 0.2 s to expand, then the mean of 0.8 s.
    const int settle = static_cast<int>(std::lround((is_fixed ? 0.01 : 0.2) / dt));
    const int average = static_cast<int>(std::lround((is_fixed ? 0.01 : 0.8) / dt));
    double dp = 0, supported = 0, momentum_start = 0, momentum_end = 0;
    for (int k = 0; k < settle + average; ++k) {
      s.step();
      if (k < settle) continue;
      const auto& p = s.dem().particles();
      double walls = 0, momentum = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        walls += p.force[1][i] + p.mass[i] * kG - p.external_force[1][i];
        momentum += p.mass[i] * p.v[1][i];
      }
      dp += bed.pressure_drop() / average;
      supported += walls / area / average;
      (k == settle ? momentum_start : momentum_end) = momentum;
    }
    const double inertia = (momentum_end - momentum_start) / ((average - 1) * dt) / area;
    drops.push_back(dp);
    std::cout << "fluidization: U " << u << " m/s: dp " << dp << " Pa = " << dp / weight
              << " of the net weight " << weight << " Pa; walls and plate carry " << supported
              << " Pa; momentum change " << inertia << " Pa\n";
    // Newton: drag (the gas's dp) + wall support = weight + rate of momentum, to 1%.
    EXPECT_NEAR(dp + supported - inertia, weight, 0.01 * weight);
    if (!is_fixed) {
      EXPECT_NEAR(dp, weight, 0.03 * weight);
    }
  }
  // Rising: every fixed level above the one before and below the weight.
  for (std::size_t k = 1; k < fixed.size(); ++k) EXPECT_GT(drops[k], 1.3 * drops[k - 1]);
  EXPECT_LT(drops[fixed.size() - 1], 0.8 * weight);
  // Least squares dp = a U + b U^2 through the fixed levels, and its crossing of the level.
  double suu = 0, suuu = 0, su4 = 0, sup = 0, su2p = 0;
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    const double u = fixed[k];
    suu += u * u;
    suuu += u * u * u;
    su4 += u * u * u * u;
    sup += u * drops[k];
    su2p += u * u * drops[k];
  }
  const double det = suu * su4 - suuu * suuu;
  const double a = (sup * su4 - su2p * suuu) / det, b = (suu * su2p - suuu * sup) / det;
  double level = 0;
  for (std::size_t k = fixed.size(); k < drops.size(); ++k)
    level += drops[k] / static_cast<double>(fluidized.size());
  const double u_mf = (-a + std::sqrt(a * a + 4 * b * level)) / (2 * b);
  const double u_mf_ergun = ergun_minimum_fluidization(voidage);
  std::cout << "fluidization: voidage " << voidage << ", level " << level / weight
            << " of the weight; u_mf " << u_mf << " m/s, Ergun " << u_mf_ergun << " m/s (ratio "
            << u_mf / u_mf_ergun << ")\n";
  EXPECT_NEAR(level, weight, 0.03 * weight);
  EXPECT_NEAR(u_mf, u_mf_ergun, 0.10 * u_mf_ergun);
}

// ---- 5. conservation -----------------------------------------------------------------------

// A 20 x 40 mm box, 8 x 16 cells: air in at 0.5 m/s and 273 K at the bottom, out at the top; the
// left wall at 373 K for the gas (fixed temperature) and for the particles (Eqs. 16-17). Two
// held columns of particles lean on the hot wall and on each other (conduction wall-particle and
// particle-particle), and 56 free particles fall through the rising gas (the void fraction moves:
// d(alpha)/dt in Eqs. 18 and 23). 0.05 s, 250 gas steps. With a smoothing width, the solids
// fraction and the reactions are spread by diffusion over it (coupling/smoothing.hpp).
struct HotWallBox {
  static constexpr double kWidth = 0.02, kHeight = 0.04, kHot = 373, kCold = 273, kU = 0.5;
  mesh::Mesh mesh;
  std::unique_ptr<dem::DemSolver> dem;
  std::unique_ptr<CoupledSolver> solver;

  // columns: the mesh's cells across (twice as many up); adjust_gas: changes to the gas.
  explicit HotWallBox(double smoothing_width = 0,
                      const std::string& energy_convection = "linear_upwind", int columns = 8,
                      const std::function<void(GasPhase&)>& adjust_gas = {})
      : mesh(mesh::make_rectangle_mesh(columns, 2 * columns, kWidth, kHeight)) {
    std::vector<dem::WallProperties> walls;
    for (const std::string& name : mesh.patch_names()) {
      dem::WallProperties w{name};
      if (name == "left") {
        w.adiabatic = false;
        w.temperature = kHot;
      }
      walls.push_back(w);
    }
    dem::ParticleStore2 p;
    const double r = 0.5 * kD, overlap = 0.02 * r;
    for (int k = 0; k < 30; ++k) {  // held: pressed 2% of r into the wall and into each other
      const double y = 5e-3 + k * (kD - overlap);
      add_glass(p, {{r - overlap, y}});
      add_glass(p, {{3 * r - 3 * overlap, y}});
    }
    const std::size_t held = p.size();
    for (int i = 0; i < 8; ++i) {
      for (int j = 0; j < 7; ++j) add_glass(p, {{8e-3 + i * 1.5 * kD, 25e-3 + j * 1.5 * kD}});
    }
    const Vec2 gravity{{0, -kG}};
    dem = std::make_unique<dem::DemSolver>(dem_settings(2e-5, gravity, 1.5e-3, 0.25e-3),
                                           contact_law(1e3), dem::walls_from_mesh(mesh, walls),
                                           std::move(p));
    dem->frozen.assign(dem->particles().size(), 0);
    std::fill(dem->frozen.begin(), dem->frozen.begin() + static_cast<std::ptrdiff_t>(held), 1);
    GasPhase gas = make_gas({{"bottom", "inlet", kU, kCold},
                             {"right", "wall"},
                             {"top", "outlet"},
                             {"left", "wall", 0, kHot}},
                            kCold);
    gas.energy_settings.convection = energy_convection;
    if (adjust_gas) adjust_gas(gas);
    CouplingSettings settings = coupling_settings(gravity);
    settings.void_fraction.smoothing_width = smoothing_width;
    solver = std::make_unique<CoupledSolver>(mesh, *dem, gas, settings);
  }

  // Enthalpy above 273 K of the gas, alpha rho c_f (T - 273) V (Eq. 23's storage) [J].
  [[nodiscard]] double gas_enthalpy() const {
    double h = 0;
    const auto& t = solver->gas_temperature();
    const auto& alpha = solver->flow().void_fraction();
    for (int c = 0; c < mesh.n_cells(); ++c) {
      const auto k = static_cast<std::size_t>(c);
      h += alpha[k] * kRhoGas * kGasCp * (t[k] - kCold) * mesh.cell_volumes[k] * kD;
    }
    return h;
  }
  [[nodiscard]] double particle_enthalpy() const {
    const auto& p = solver->dem().particles();
    double h = 0;
    for (std::size_t i = 0; i < p.size(); ++i) h += p.heat_capacity[i] * (p.temperature[i] - kCold);
    return h;
  }
};

// Newton's third law and the heat balance of the exchange (Eqs. 30, 33) in every gas step of a
// running coupled solver: CoupledSolver::balance() sums agree to round-off (1e-12 of the sum of
// the magnitudes), with the cell shares alone and smoothed over 5 mm (two cells, the smoothing
// solve's residual then counts too).
class CoupledConservation : public ::testing::TestWithParam<double> {};

TEST_P(CoupledConservation, ExchangeBalancesToRoundOffInEveryStep) {
  HotWallBox box(GetParam());
  CoupledSolver& s = *box.solver;
  double worst_force = 0, worst_heat = 0;
  for (int k = 0; k < 250; ++k) {
    s.step();
    const auto& p = s.dem().particles();
    double force_scale = 0, heat_scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      force_scale += std::hypot(p.external_force[0][i], p.external_force[1][i]);
      heat_scale += std::abs(p.external_heat_rate[i]);
    }
    const ExchangeBalance& b = s.balance();
    const Vec2 force = b.force_on_particles + b.force_on_gas;
    worst_force = std::max(worst_force, norm(force) / force_scale);
    if (heat_scale > 0) {
      worst_heat = std::max(worst_heat, std::abs(b.heat_to_particles + b.heat_to_gas) / heat_scale);
    }
    ASSERT_GT(force_scale, 0);
  }
  std::cout << "exchange balance: worst |F_p + F_g| / sum |F_p| " << worst_force
            << ", worst |Q_p + Q_g| / sum |Q_p| " << worst_heat << "\n";
  EXPECT_LT(worst_force, 1e-12);
  EXPECT_LT(worst_heat, 1e-12);
  EXPECT_GT(std::abs(s.balance().heat_to_particles), 0);
}

// The first law over the run: heat in through the boundaries (gas side: the energy equation's
// wall heat flux, times the depth d_p, on the hot wall and by conduction at the inlet; particle
// side: the DEM's wall conduction, Eqs. 16-17) equals the enthalpy the gas carries out less what
// it brings in, plus the rise of the gas's and the particles' enthalpy, to 2%. Enthalpies are
// counted above 273 K, which the mass balance (checked) makes exact.
TEST_P(CoupledConservation, HotWallHeatEqualsEnthalpyOutflowPlusStorage) {
  HotWallBox box(GetParam());
  CoupledSolver& s = *box.solver;
  const mesh::Mesh& m = box.mesh;
  const int ni = m.n_internal_faces();
  const double dt = s.time_step();
  const double gas_start = box.gas_enthalpy(), particles_start = box.particle_enthalpy();
  double wall_to_gas = 0, inlet_conduction = 0, wall_to_particles = 0, convected = 0;
  double mass_out = 0, mass_in = 0, mass_stored = 0;
  double mass_start = 0;
  for (int c = 0; c < m.n_cells(); ++c) {
    mass_start += s.flow().void_fraction()[static_cast<std::size_t>(c)] * kRhoGas *
                  m.cell_volumes[static_cast<std::size_t>(c)] * kD;
  }
  const auto& walls = s.dem().walls();
  for (int k = 0; k < 250; ++k) {
    s.step();
    const std::vector<double> q = s.wall_heat_flux();
    const std::vector<double> t_b = s.energy()->boundary_temperature();
    const auto& flux = s.flow().mass_flux();
    for (int f = ni; f < m.n_faces(); ++f) {
      const auto b = static_cast<std::size_t>(f - ni);
      const std::string& patch = m.patches[static_cast<std::size_t>(m.patch_of_face(f))].name;
      (patch == "bottom" ? inlet_conduction : wall_to_gas) += q[b] * kD * dt;
      convected +=
          flux[static_cast<std::size_t>(f)] * kGasCp * (t_b[b] - HotWallBox::kCold) * kD * dt;
      mass_out += flux[static_cast<std::size_t>(f)] * kD * dt;
      if (patch == "bottom") mass_in -= flux[static_cast<std::size_t>(f)] * kD * dt;
    }
    for (std::size_t f = 0; f < s.feature_heat_rate().size(); ++f) {
      if (walls.walls[walls.feature_wall(static_cast<std::uint32_t>(f))].name == "left") {
        wall_to_particles += s.feature_heat_rate()[f] * dt;
      }
    }
  }
  for (int c = 0; c < m.n_cells(); ++c) {
    mass_stored += s.flow().void_fraction()[static_cast<std::size_t>(c)] * kRhoGas *
                   m.cell_volumes[static_cast<std::size_t>(c)] * kD;
  }
  mass_stored -= mass_start;
  const double gas_rise = box.gas_enthalpy() - gas_start;
  const double particle_rise = box.particle_enthalpy() - particles_start;
  const double heat_in = wall_to_gas + inlet_conduction + wall_to_particles;
  const double accounted = convected + gas_rise + particle_rise;
  std::cout << "energy balance over " << s.time() << " s: hot wall to gas " << wall_to_gas
            << " J, inlet conduction " << inlet_conduction << " J, hot wall to particles "
            << wall_to_particles << " J; convected out " << convected << " J, gas rise " << gas_rise
            << " J, particle rise " << particle_rise
            << " J; in / accounted - 1 = " << heat_in / accounted - 1 << "; mass out + stored "
            << mass_out + mass_stored << " kg of " << mass_in << " kg in; coldest gas "
            << *std::min_element(s.gas_temperature().begin(), s.gas_temperature().end()) << " K\n";
  EXPECT_NEAR(accounted, heat_in, 0.02 * heat_in);
  EXPECT_GT(wall_to_particles, 0.05 * heat_in);  // both paths carry heat
  EXPECT_GT(wall_to_gas, 0.05 * heat_in);
  EXPECT_GT(particle_rise, 0.0);
  EXPECT_NEAR(mass_out + mass_stored, 0.0, 1e-9 * mass_in);
}

// No source colder than 273 K or hotter than 373 K: the gas inflow and the particles start at
// 273 K and the only heat comes from the 373 K wall, so the gas temperature must stay within
// [273, 373] K in every cell and step (maximum principle). The energy equation is convected by
// first-order upwind here, an M-matrix with the continuity the pressure solve gives, so the
// gas solver keeps the principle exactly (the linear schemes' explicit deferred correction
// undershoots by some 0.3 K on its own in this box). What could break it is the exchange: a
// particle that straddles a hot and a cold cell, or whose heat the smoothing spreads into cells
// without particles, must not cool a cell below its particles' temperature (exchange.hpp; the
// exchange that shared out each particle's net heat went to 272.93 K, and 270.3 K smoothed).
TEST_P(CoupledConservation, GasTemperatureStaysWithinTheInletAndWallTemperatures) {
  HotWallBox box(GetParam(), "upwind");
  CoupledSolver& s = *box.solver;
  double coldest = HotWallBox::kHot, hottest = HotWallBox::kCold;
  for (int k = 0; k < 250; ++k) {
    s.step();
    const auto& t = s.gas_temperature();
    coldest = std::min(coldest, *std::min_element(t.begin(), t.end()));
    hottest = std::max(hottest, *std::max_element(t.begin(), t.end()));
  }
  std::cout << "gas temperature over 0.05 s: " << coldest << " to " << hottest
            << " K; heat exchange number " << s.heat_exchange_number() << "\n";
  EXPECT_GE(coldest, HotWallBox::kCold - 1e-9);
  EXPECT_LE(hottest, HotWallBox::kHot + 1e-9);
  EXPECT_GT(hottest, HotWallBox::kCold + 5);  // the wall heats the gas
}

INSTANTIATE_TEST_SUITE_P(SharesAndSmoothed, CoupledConservation, ::testing::Values(0.0, 5e-3),
                         [](const auto& param_info) {
                           return param_info.param == 0 ? std::string("CellShares")
                                                        : std::string("Smoothed5mm");
                         });

// ---- 6. threads ----------------------------------------------------------------------------

// On two or more threads the DEM sub-steps and the gas step run side by side (coupled_solver.hpp),
// with a nested team for the DEM on three; every part's sums are ordered the same on any thread
// count, so 100 gas steps of the hot-wall box (smoothed, so the smoothing solve is in the chain)
// give the same bits on 1, 2 and 3 threads: particle positions, velocities and temperatures, gas
// velocity, pressure and temperature.
TEST(CoupledThreads, SameBitsOnOneTwoAndThreeThreads) {
  struct State {
    std::vector<double> particles, gas;
  };
  const auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    HotWallBox box(5e-3);
    for (int k = 0; k < 100; ++k) box.solver->step();
    omp_set_num_threads(saved);
    State state;
    const auto& p = box.solver->dem().particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int d = 0; d < 2; ++d) {
        state.particles.push_back(p.x[d][i]);
        state.particles.push_back(p.v[d][i]);
      }
      state.particles.push_back(p.temperature[i]);
    }
    for (const Vec3& u : box.solver->flow().velocity()) {
      state.gas.push_back(u[0]);
      state.gas.push_back(u[1]);
    }
    const auto& pressure = box.solver->flow().pressure();
    const auto& temperature = box.solver->gas_temperature();
    state.gas.insert(state.gas.end(), pressure.begin(), pressure.end());
    state.gas.insert(state.gas.end(), temperature.begin(), temperature.end());
    return state;
  };
  const State one = run(1);
  for (int threads : {2, 3}) {
    const State many = run(threads);
    ASSERT_EQ(many.particles.size(), one.particles.size());
    ASSERT_EQ(many.gas.size(), one.gas.size());
    std::size_t particle_differences = 0, gas_differences = 0;
    for (std::size_t k = 0; k < one.particles.size(); ++k) {
      particle_differences += one.particles[k] != many.particles[k] ? 1 : 0;
    }
    for (std::size_t k = 0; k < one.gas.size(); ++k) {
      gas_differences += one.gas[k] != many.gas[k] ? 1 : 0;
    }
    EXPECT_EQ(particle_differences, 0U) << threads << " threads";
    EXPECT_EQ(gas_differences, 0U) << threads << " threads";
  }
}

// On two threads the next step's exchange is done ahead, beside the gas's k-epsilon, and taken
// up only if nothing it read has changed (CoupledSolver::step). Changed between steps here, in
// turn every third step, a particle's velocity and temperature and a cell's gas velocity: the
// runs on 1 and 2 threads still give the same bits (a stale exchange taken up would give the
// changed particle the loads of its old state), and on 2 threads exchanges were done ahead and
// taken up (43 of the 60 steps on a quiet 2-core machine: all but those after a change); 3
// threads (the DEM on a nested team of two) give the same bits.
TEST(CoupledThreads, AnExchangeDoneAheadGivesWayToAChangeBetweenSteps) {
  const auto run = [](int threads, std::int64_t& ahead) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    // A gas of 2,048 cells with k-epsilon: the gas's part the longer, its k-epsilon longer
    // than the energy equation beside it (solved to the cases' tolerance, as in the paper's).
    HotWallBox box(5e-3, "linear_upwind", 32, [](GasPhase& gas) {
      gas.turbulence = "k_epsilon";
      gas.energy_settings.solver = {"bicgstab_dilu", 1e-8, 1000};
    });
    CoupledSolver& s = *box.solver;
    const std::size_t moving = s.dem().particles().size() - 1;
    for (int k = 0; k < 60; ++k) {
      // Every third step from the tenth one, one of the three changes.
      if (k >= 10 && k % 3 == 0) {
        switch (k / 3 % 3) {
          case 0:
            s.dem().particles().v[0][moving] += 0.05;
            break;
          case 1:
            s.dem().particles().temperature[moving] += 10.0;
            break;
          default:
            s.flow().velocity()[5][0] += 0.1;
            break;
        }
      }
      s.step();
    }
    omp_set_num_threads(saved);
    ahead = s.seconds().exchanges_ahead;
    std::vector<double> state;
    const auto& p = s.dem().particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
      state.insert(state.end(), {p.x[0][i], p.x[1][i], p.v[0][i], p.v[1][i], p.temperature[i]});
    }
    for (const Vec3& u : s.flow().velocity()) state.insert(state.end(), {u[0], u[1]});
    state.insert(state.end(), s.gas_temperature().begin(), s.gas_temperature().end());
    return state;
  };
  std::int64_t ahead_one = 0, ahead_two = 0, ahead_three = 0;
  const std::vector<double> one = run(1, ahead_one), two = run(2, ahead_two),
                            three = run(3, ahead_three);  // three: the DEM's nested team
  std::cout << "exchanges done ahead and taken up: " << ahead_one << " on 1 thread, " << ahead_two
            << " of 60 on 2, " << ahead_three << " on 3\n";
  EXPECT_EQ(ahead_one, 0);
  EXPECT_GT(ahead_two, 0);
  for (const std::vector<double>* many : {&two, &three}) {
    ASSERT_EQ(one.size(), many->size());
    std::size_t differences = 0;
    for (std::size_t k = 0; k < one.size(); ++k) differences += one[k] != (*many)[k] ? 1 : 0;
    EXPECT_EQ(differences, 0U) << (many == &two ? 2 : 3) << " threads";
  }
}

// The box above holds too few particles for the threaded paths (the DEM's loops and the void
// fraction's blocks start at 2,048 items): a bed of 2,975 beads blown by gas at 1.2 m/s from a
// hexagonal packing, with a hot wall, over 40 gas steps (400 DEM steps, with rebuilds) gives the
// same bits on 1 and 2 threads: the DEM in parts beside the gas, and step 1 on either thread.
TEST(CoupledThreads, SameBitsOnOneAndTwoThreadsInABedOfThousands) {
  const auto run = [](int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    const mesh::Mesh mesh = mesh::make_rectangle_mesh(12, 18, 0.06, 0.09);
    std::vector<dem::WallProperties> walls;
    for (const std::string& name : mesh.patch_names()) {
      dem::WallProperties w{name};
      if (name == "left") {
        w.adiabatic = false;
        w.temperature = 373;
      }
      walls.push_back(w);
    }
    dem::ParticleStore2 p;
    add_hexagonal_bed(p, 60, 50, 0.5 * kD);
    const Vec2 gravity{{0, -kG}};
    dem::DemSolver dem(dem_settings(2e-5, gravity, 1.25e-3, 0.25e-3), contact_law(1e3),
                       dem::walls_from_mesh(mesh, walls), std::move(p));
    GasPhase gas = make_gas({{"bottom", "inlet", 1.2, 273},
                             {"right", "wall"},
                             {"top", "outlet"},
                             {"left", "wall", 0, 373}},
                            273);
    CouplingSettings settings = coupling_settings(gravity);
    settings.void_fraction.smoothing_width = 2e-3;
    CoupledSolver s(mesh, dem, gas, settings);
    for (int k = 0; k < 100; ++k) s.step();
    omp_set_num_threads(saved);
    std::vector<double> state;
    const auto& q = s.dem().particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
      state.insert(state.end(),
                   {q.x[0][i], q.x[1][i], q.v[0][i], q.v[1][i], q.omega[i], q.temperature[i]});
    }
    for (const Vec3& u : s.flow().velocity()) state.insert(state.end(), {u[0], u[1]});
    state.insert(state.end(), s.gas_temperature().begin(), s.gas_temperature().end());
    std::cout << threads << " threads: " << s.dem().statistics().rebuilds << " rebuilds, "
              << s.dem().statistics().particle_contacts << " contacts\n";
    return state;
  };
  const std::vector<double> one = run(1), two = run(2);
  ASSERT_EQ(one.size(), two.size());
  std::size_t differences = 0, first = one.size();
  for (std::size_t k = 0; k < one.size(); ++k) {
    if (one[k] != two[k]) {
      ++differences;
      first = std::min(first, k);
    }
  }
  EXPECT_EQ(differences, 0U) << "first at " << first;
}

}  // namespace
}  // namespace ember::coupling
