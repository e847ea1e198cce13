// Verification of laminar flow and heat transfer: a heated circular cylinder in a uniform
// cross-flow at Re = U D / nu = 20 and 40 (steady, symmetric wake), Pr 0.71. Drag coefficient
// against Dennis & Chang (1970), C_d = 2.045 (Re 20) and 1.522 (Re 40); mean Nusselt number
// against the correlation Lange, Durst & Breuer (1998) fitted to their numerical results for
// air, Nu = 0.082 Re^0.5 + 0.734 Re^x, x = 0.05 + 0.226 Re^0.085: 2.41 (Re 20), 3.28 (Re 40).
// Mesh: data/cylinder.geo (triangles, D/33 on the cylinder, slip sides 15 D from the axis).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numbers>

#include "cfd/energy.hpp"
#include "cfd/simplec.hpp"
#include "cfd_test_util.hpp"

namespace ember::cfd {
namespace {

struct CylinderResult {
  double drag = 0.0;
  double nusselt = 0.0;
  int iterations = 0;
  double seconds = 0.0;
  int cells = 0;
};

CylinderResult run_cylinder(const mesh::Mesh& m, double reynolds) {
  const auto start = std::chrono::steady_clock::now();
  constexpr double kDiameter = 1.0, kSpeed = 1.0, kPrandtl = 0.71;
  const FluidProperties fluid{1.0, kSpeed * kDiameter / reynolds};
  FlowSettings settings;
  settings.velocity_relaxation = 0.9;
  settings.momentum_solver = {"bicgstab_diagonal", 1e-8, 1000};
  settings.pressure_solver = {"direct_ldlt", 1e-10, 1};
  FlowSolver flow(m, fluid,
                  {{"inlet", "velocity_inlet", {{kSpeed, 0.0, 0.0}}, 0.0, nullptr},
                   {"outlet", "pressure_outlet", {}, 0.0, nullptr},
                   {"sides", "slip", {}, 0.0, nullptr},
                   {"cylinder", "no_slip_wall", {}, 0.0, nullptr}},
                  settings);
  for (auto& u : flow.velocity()) u = Vec3{{kSpeed, 0.0, 0.0}};
  flow.initialise_flux();
  CylinderResult r;
  r.cells = m.n_cells();
  r.iterations = flow.solve_steady(1e-6, 3000);

  // Force on the cylinder: pressure p_f S_f (S_f points out of the gas, into the cylinder) and
  // the viscous traction mu |S| (u - u_w)/y, u taken at the foot of the face normal.
  const auto grad = flow.velocity_gradient();
  const std::vector<double> pb = flow.boundary_pressure();
  const mesh::Patch& wall = m.patch("cylinder");
  const int ni = m.n_internal_faces();
  double fx = 0.0;
  for (int f = wall.start; f < wall.end(); ++f) {
    const int c = m.owner[f];
    const Vec3 n = m.face_area_vectors[f] * (1.0 / m.face_areas[f]);
    const Vec3& d = m.face_deltas[f];
    const Vec3 t = d - n * dot(d, n);
    const double u = flow.velocity()[c][0] + dot(grad[0][c], t);
    fx += pb[f - ni] * m.face_area_vectors[f][0] +
          fluid.viscosity * m.face_areas[f] * u * boundary_delta(m, f);
  }
  r.drag = fx / (0.5 * fluid.density * kSpeed * kSpeed * kDiameter);

  const ThermalProperties thermal{1000.0, fluid.viscosity * 1000.0 / kPrandtl, 0.85};
  EnergySolver energy(m, fluid, thermal,
                      {{"inlet", "inlet", 0.0},
                       {"outlet", "outlet", 0.0},
                       {"sides", "adiabatic", 0.0},
                       {"cylinder", "fixed_temperature", 1.0}},
                      {"linear_upwind", {"bicgstab_ilu", 1e-12, 1000}, 1.0});
  energy.solve_steady(flow, nullptr, 1e-9, 100);
  const std::vector<double> q = energy.wall_heat_flux();
  double heat = 0.0;
  for (int f = wall.start; f < wall.end(); ++f) heat += q[f - ni];
  // Nu = h D / k with h = Q / (pi D (T_w - T_inf)).
  r.nusselt = heat / (std::numbers::pi * kDiameter) * kDiameter / thermal.conductivity;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

double lange_nusselt(double re) {
  const double x = 0.05 + 0.226 * std::pow(re, 0.085);
  return 0.082 * std::sqrt(re) + 0.734 * std::pow(re, x);
}

TEST(HeatedCylinder, DragAndNusseltAtRe20And40) {
  // The defaults of the .geo: 6,260 triangles. Halving the wall size (12,893 cells) moves C_d
  // and Nu by less than 0.3%; what is left against the references is mostly the 1/30 blockage.
  const mesh::Mesh m = testing::load("cylinder.geo", {});
  for (const auto& [re, cd_ref] : {std::pair{20.0, 2.045}, std::pair{40.0, 1.522}}) {
    const CylinderResult r = run_cylinder(m, re);
    const double nu_ref = lange_nusselt(re);
    std::cout << "cylinder Re " << re << ": " << r.cells << " cells, " << r.iterations
              << " iterations, " << r.seconds << " s; C_d " << r.drag << " vs " << cd_ref << " ("
              << 100.0 * (r.drag / cd_ref - 1.0) << "%), Nu " << r.nusselt << " vs " << nu_ref
              << " (" << 100.0 * (r.nusselt / nu_ref - 1.0) << "%)\n";
    EXPECT_NEAR(r.drag / cd_ref, 1.0, 0.05);
    EXPECT_NEAR(r.nusselt / nu_ref, 1.0, 0.05);
  }
}

}  // namespace
}  // namespace ember::cfd
