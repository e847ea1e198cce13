// Verification of the k-epsilon model with standard wall functions (turbulence.hpp) and of the
// energy equation with the thermal wall function (energy.hpp): a plane channel, half of it
// with a symmetry plane, 150 half-heights long so that the flow develops from a uniform inlet;
// the wall shear stress near the end against Dean's (1978) correlation for fully developed
// channel flow, C_f = 0.073 Re_m^(-1/4), Re_m = U_m 2h / nu; then heated walls: the energy
// balance (heat through the wall = enthalpy rise) and the Nusselt number against Dittus-Boelter.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>

#include "cfd/energy.hpp"
#include "cfd/simplec.hpp"
#include "cfd/turbulence.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::cfd {
namespace {

struct Channel {
  double reynolds;  // Re_m = U_m 2h / nu (Dean 1978)
  int nx;
  int ny;  // first cell centre at y+ = 49 (Re 4e4) and 92 (Re 1e5)
  double half_height = 1.0;
  double length = 150.0;
  double speed = 1.0;
};

struct ChannelResult {
  double cf = 0.0;
  double y_plus = 0.0;
  double nusselt = 0.0;
  double balance = 0.0;  // (wall heat - enthalpy rise) / wall heat
  int iterations = 0;
};

ChannelResult run_channel(const Channel& ch) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(ch.nx, ch.ny, ch.length, ch.half_height);
  const FluidProperties fluid{1.0, ch.speed * 2.0 * ch.half_height / ch.reynolds};
  FlowSettings settings;
  settings.velocity_relaxation = 0.7;
  settings.momentum_solver = {"bicgstab_diagonal", 1e-8, 1000};
  settings.pressure_solver = {"direct_ldlt", 1e-10, 1};
  FlowSolver flow(m, fluid,
                  {{"left", "velocity_inlet", {{ch.speed, 0.0, 0.0}}, 0.0, nullptr},
                   {"right", "pressure_outlet", {}, 0.0, nullptr},
                   {"top", "slip", {}, 0.0, nullptr},
                   {"bottom", "no_slip_wall", {}, 0.0, nullptr}},
                  settings);
  const double intensity = 0.05, length_scale = 0.1 * ch.half_height;
  auto turbulence = make_turbulence_model("k_epsilon", m, fluid,
                                          {{"left", "inlet", ch.speed, intensity, length_scale},
                                           {"right", "outlet"},
                                           {"top", "symmetry"},
                                           {"bottom", "wall"}});
  const InletTurbulence in = inlet_turbulence(ch.speed, intensity, length_scale);
  turbulence->initialise(in.k, in.epsilon);
  for (auto& u : flow.velocity()) u = Vec3{{ch.speed, 0.0, 0.0}};
  flow.initialise_flux();
  ChannelResult r;
  double residual = 1.0;
  for (; r.iterations < 3000 && residual > 1e-6; ++r.iterations) {
    residual = flow.iterate().momentum_residual;
    turbulence->correct(flow);
  }
  EXPECT_LE(residual, 1e-6) << "not converged";

  // Wall shear stress averaged over 0.8 L < x < 0.95 L (away from the outlet).
  const std::vector<double> tau = turbulence->wall_shear_stress(flow);
  const mesh::Patch& wall = m.patch("bottom");
  const int ni = m.n_internal_faces();
  double tau_sum = 0.0, count = 0.0;
  for (int f = wall.start; f < wall.end(); ++f) {
    const double x = m.face_centres[f][0];
    if (x < 0.8 * ch.length || x > 0.95 * ch.length) continue;
    tau_sum += tau[f - ni];
    r.y_plus += std::sqrt(tau[f - ni] / fluid.density) / boundary_delta(m, f) * fluid.density /
                fluid.viscosity;
    count += 1.0;
  }
  r.cf = tau_sum / count / (0.5 * fluid.density * ch.speed * ch.speed);
  r.y_plus /= count;

  // Heated wall (Pr 0.71): the thermal wall function of Jayatilleke.
  const ThermalProperties thermal{1000.0, fluid.viscosity * 1000.0 / 0.71, 0.85};
  const double t_in = 0.0, t_wall = 1.0;
  EnergySolver energy(m, fluid, thermal,
                      {{"left", "inlet", t_in},
                       {"right", "outlet", 0.0},
                       {"top", "adiabatic", 0.0},
                       {"bottom", "fixed_temperature", t_wall}},
                      {"upwind", {"bicgstab_diagonal", 1e-12, 1000}, 1.0});
  energy.solve_steady(flow, turbulence.get(), 1e-9, 50);
  const std::vector<double> q = energy.wall_heat_flux();
  const std::vector<double> tb = energy.boundary_temperature();
  double wall_heat = 0.0, enthalpy = 0.0;
  for (int f = ni; f < m.n_faces(); ++f) {
    wall_heat += q[f - ni];
    enthalpy += thermal.specific_heat * flow.mass_flux()[f] * tb[f - ni];
  }
  r.balance = (wall_heat - enthalpy) / wall_heat;
  // Nusselt number at x = 0.85 L on the hydraulic diameter 4h: q_w D_h / (k (T_w - T_b)), T_b
  // the mass-flux weighted bulk temperature of the column of cells there.
  const double x_probe = 0.85 * ch.length;
  const double dx = ch.length / ch.nx;
  double flux_t = 0.0, flux = 0.0, q_wall = 0.0;
  for (int c = 0; c < m.n_cells(); ++c) {
    if (std::abs(m.cell_centres[c][0] - x_probe) > 0.5 * dx) continue;
    flux_t += flow.velocity()[c][0] * energy.temperature()[c] * m.cell_volumes[c];
    flux += flow.velocity()[c][0] * m.cell_volumes[c];
  }
  for (int f = wall.start; f < wall.end(); ++f) {
    if (std::abs(m.face_centres[f][0] - x_probe) <= 0.5 * dx) q_wall = q[f - ni] / m.face_areas[f];
  }
  r.nusselt = q_wall * 4.0 * ch.half_height / (thermal.conductivity * (t_wall - flux_t / flux));
  return r;
}

TEST(TurbulentChannel, WallShearMatchesDeansCorrelationAndHeatBalances) {
  for (const Channel& ch : {Channel{4e4, 75, 10}, Channel{1e5, 100, 12}}) {
    const auto start = std::chrono::steady_clock::now();
    const ChannelResult r = run_channel(ch);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double dean = 0.073 * std::pow(ch.reynolds, -0.25);
    // Dittus-Boelter (heating), Re on D_h = 4h: Nu = 0.023 Re^0.8 Pr^0.4.
    const double dittus = 0.023 * std::pow(2.0 * ch.reynolds, 0.8) * std::pow(0.71, 0.4);
    std::cout << "turbulent channel Re_m " << ch.reynolds << ": " << ch.nx * ch.ny << " cells, "
              << r.iterations << " iterations, " << seconds << " s; C_f " << r.cf << " vs Dean "
              << dean << " (" << 100.0 * (r.cf / dean - 1.0) << "%), y+ " << r.y_plus << "; Nu "
              << r.nusselt << " vs Dittus-Boelter " << dittus << " ("
              << 100.0 * (r.nusselt / dittus - 1.0) << "%), heat balance " << r.balance << "\n";
    EXPECT_NEAR(r.cf / dean, 1.0, 0.10);
    EXPECT_GT(r.y_plus, 30.0);
    EXPECT_LT(r.y_plus, 100.0);
    EXPECT_LT(std::abs(r.balance), 1e-6);
    // Dittus-Boelter is itself a fit within about +-15% of the data (Incropera Sec. 8.5).
    EXPECT_NEAR(r.nusselt / dittus, 1.0, 0.15);
  }
}

// Decay of homogeneous turbulence (no mean shear, no walls): Eqs. 21-22 reduce to dk/dt = -eps,
// deps/dt = -c2 eps^2 / k, with the exact solution k = k0 (1 + (c2 - 1) eps0 t / k0)^(-1/(c2 - 1))
// (Pope 2000, Sec. 10.4). Checks the transient path (begin_time_step, correct(flow, dt)) and its
// first order in time.
TEST(TurbulenceDecay, KEpsilonMatchesTheExactDecayAtFirstOrderInTime) {
  const mesh::Mesh m = mesh::make_rectangle_mesh(3, 3, 1.0, 1.0);
  const FluidProperties fluid{1.2, 1e-5};
  FlowSolver flow(m, fluid,
                  {{"left", "slip"}, {"right", "slip"}, {"top", "slip"}, {"bottom", "slip"}});
  flow.initialise_flux();  // at rest
  const double k0 = 0.1, eps0 = 0.05, end = 4.0 * k0 / eps0, c2 = 1.92;
  const double exact = k0 * std::pow(1.0 + (c2 - 1.0) * eps0 * end / k0, -1.0 / (c2 - 1.0));
  std::vector<double> error, steps;
  for (int n : {80, 160, 320}) {
    auto model = make_turbulence_model(
        "k_epsilon", m, fluid,
        {{"left", "symmetry"}, {"right", "symmetry"}, {"top", "symmetry"}, {"bottom", "symmetry"}});
    model->initialise(k0, eps0);
    const double dt = end / n;
    for (int step = 0; step < n; ++step) {
      model->begin_time_step();
      for (int outer = 0; outer < 30; ++outer) model->correct(flow, dt);
    }
    double worst = 0.0;
    for (double k : model->k()) worst = std::max(worst, std::abs(k - exact));
    error.push_back(worst / exact);
    steps.push_back(dt);
  }
  const double order = std::log(error[0] / error[2]) / std::log(steps[0] / steps[2]);
  std::cout << "k-epsilon decay: relative k errors " << error[0] << ", " << error[1] << ", "
            << error[2] << "; order in time " << order << "\n";
  EXPECT_LT(error[2], 0.02);
  EXPECT_NEAR(order, 1.0, 0.15);
}

}  // namespace
}  // namespace ember::cfd
