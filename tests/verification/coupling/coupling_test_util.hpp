// Builders shared by the coupled CFD-DEM verification tests: the gas conditions of a
// make_rectangle_mesh box, a DEM on the same box, hexagonal beds, and the analytic laws the
// tests compare with (Di Felice terminal velocity, Ergun).
#pragma once

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "coupling/coupled_solver.hpp"
#include "coupling/drag/di_felice.hpp"
#include "dem/dem_solver.hpp"
#include "dem/insertion.hpp"
#include "dem/walls_from_mesh.hpp"
#include "mesh/mesh_builder.hpp"

namespace ember::coupling::testing {

// Table 1: air and glass.
inline constexpr double kRhoGas = 1.225, kMu = 1.72e-5, kGasK = 0.0242, kGasCp = 1006;
inline constexpr double kD = 1e-3, kRhoP = 2600, kCp = 800, kG = 9.81;
inline constexpr double kParticleVolume = std::numbers::pi * kD * kD * kD / 6;

// One gas condition per patch: inlet (upwards `velocity`, `temperature`), outlet (p = 0),
// slip, wall (no-slip; adiabatic unless temperature > 0).
struct Boundary {
  std::string patch, type;
  double velocity = 0, temperature = 0;
};

// Laminar gas with tight solver tolerances (the tests compare to round-off or to 1%). An inlet
// velocity is read through `inlet_speed` at every assembly, so a test can change it mid-run.
inline GasPhase make_gas(const std::vector<Boundary>& boundaries, double initial_temperature,
                         const std::shared_ptr<double>& inlet_speed = nullptr) {
  GasPhase g;
  g.gas = {kRhoGas, kMu, kGasK, kGasCp};
  g.turbulence = "laminar";
  g.initial_temperature = initial_temperature;
  g.flow.momentum_solver = {"bicgstab_ilu", 1e-12, 1000};
  g.flow.pressure_solver = {"cg_ic", 1e-13, 4000};
  g.energy_settings.solver.tolerance = 1e-13;
  for (const Boundary& b : boundaries) {
    if (b.type == "inlet") {
      cfd::FlowBoundarySpec s{b.patch, "velocity_inlet", Vec3{{0, b.velocity, 0}}, 0.0, nullptr};
      if (inlet_speed) {
        *inlet_speed = b.velocity;
        s.velocity_profile = [inlet_speed](const Vec3&) { return Vec3{{0, *inlet_speed, 0}}; };
      }
      g.flow_boundaries.push_back(s);
      g.turbulence_boundaries.push_back({b.patch, "inlet", b.velocity});
      g.thermal_boundaries.push_back({b.patch, "inlet", b.temperature});
      g.initial_velocity = {{0, b.velocity}};
    } else if (b.type == "outlet") {
      g.flow_boundaries.push_back({b.patch, "pressure_outlet", {}, 0.0, nullptr});
      g.turbulence_boundaries.push_back({b.patch, "outlet"});
      g.thermal_boundaries.push_back({b.patch, "outlet"});
    } else if (b.type == "slip") {
      g.flow_boundaries.push_back({b.patch, "slip", {}, 0.0, nullptr});
      g.turbulence_boundaries.push_back({b.patch, "symmetry"});
      g.thermal_boundaries.push_back({b.patch, "adiabatic"});
    } else {
      g.flow_boundaries.push_back({b.patch, "no_slip_wall", {}, 0.0, nullptr});
      g.turbulence_boundaries.push_back({b.patch, "wall"});
      g.thermal_boundaries.push_back(
          {b.patch, b.temperature > 0 ? "fixed_temperature" : "adiabatic", b.temperature});
    }
  }
  return g;
}

inline dem::DemSettings dem_settings(double dt, Vec2 gravity, double cell_size, double skin) {
  dem::DemSettings s;
  s.time_step = dt;
  s.skin = skin;
  s.cell_size = cell_size;
  s.gravity = gravity;
  s.particle_conductivity = s.wall_conductivity = 0.77;  // glass, Table 1
  return s;
}

// Glass of Table 1: e 0.9, sliding friction 0.3, rolling friction 5e-5 m.
inline dem::ContactModel contact_law(double normal_stiffness) {
  dem::ContactParameters c;
  c.normal_stiffness = normal_stiffness;
  c.restitution = 0.9;
  c.sliding_friction = 0.3;
  c.rolling_friction = 5e-5;
  return dem::LinearSpringDashpot(c);
}

// An adiabatic DEM wall on every patch of a rectangle mesh.
inline dem::WallSet box_walls(const mesh::Mesh& m) {
  std::vector<dem::WallProperties> w;
  for (const std::string& name : m.patch_names()) w.push_back({name});
  return dem::walls_from_mesh(m, w);
}

inline void add_glass(dem::ParticleStore2& p, Vec2 x, double temperature = 273) {
  const double r = 0.5 * kD;
  const double m = dem::sphere_mass(r, kRhoP);
  p.add(static_cast<std::int64_t>(p.size()), x, r, m, dem::sphere_inertia(m, r), m * kCp,
        temperature);
}

// Rows of a touching hexagonal lattice across [0, n d]: even rows hold n particles (the end
// ones touch the side walls), odd rows n - 1, row k's centres at y0 + k sqrt(3)/2 d.
inline void add_hexagonal_bed(dem::ParticleStore2& p, int n, int rows, double y0) {
  const double row_spacing = std::sqrt(3.0) / 2 * kD;
  for (int k = 0; k < rows; ++k) {
    const bool odd = k % 2 == 1;
    for (int i = 0; i < (odd ? n - 1 : n); ++i) {
      add_glass(p, {{(i + (odd ? 1.0 : 0.5)) * kD, y0 + k * row_spacing}});
    }
  }
}

// The settling speed of one particle at void fraction alpha: Di Felice drag (Eqs. 24-28) plus
// buoyancy (Eq. 29) balance the weight, F_d(v_t) = (rho_p - rho_f) V g; by bisection.
inline double di_felice_terminal_velocity(double alpha) {
  const double net_weight = (kRhoP - kRhoGas) * kParticleVolume * kG;
  double lo = 0, hi = 50;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (DiFelice::force({{0, mid}}, alpha, kD, kRhoGas, kMu)[1] < net_weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Ergun (1952) pressure gradient of a packed bed [Pa/m] at superficial velocity u:
// 150 mu (1 - e)^2 u / (e^3 d^2) + 1.75 rho (1 - e) u^2 / (e^3 d).
inline double ergun_gradient(double voidage, double u) {
  const double e = voidage;
  return 150 * kMu * (1 - e) * (1 - e) * u / (e * e * e * kD * kD) +
         1.75 * kRhoGas * (1 - e) * u * u / (e * e * e * kD);
}

// The same from Di Felice's law for a uniform bed: n F_d with n = (1 - e) / V_p particles per
// volume and F_d at the interstitial slip u / e (Eqs. 24-28).
inline double di_felice_gradient(double voidage, double u) {
  const double f = DiFelice::force({{0, u / voidage}}, voidage, kD, kRhoGas, kMu)[1];
  return (1 - voidage) / kParticleVolume * f;
}

// Ergun's minimum fluidization velocity: the u where the Ergun gradient equals the bed's
// weight net of buoyancy per volume, (1 - e)(rho_p - rho_f) g; by bisection.
inline double ergun_minimum_fluidization(double voidage) {
  const double weight = (1 - voidage) * (kRhoP - kRhoGas) * kG;
  double lo = 0, hi = 10;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ergun_gradient(voidage, mid) < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace ember::coupling::testing
