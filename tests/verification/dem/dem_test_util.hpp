// Small builders shared by the DEM verification tests.
#pragma once

#include <vector>

#include "dem/contact/contact_model.hpp"
#include "dem/dem_solver.hpp"
#include "dem/insertion.hpp"

namespace ember::dem::test {

inline constexpr double kDensity = 2600;  // glass, Table 1
inline constexpr double kRadius = 0.5e-3;

inline ParticleStore2 one_particle(Vec2 x, Vec2 v, double omega = 0, double radius = kRadius) {
  ParticleStore2 p;
  const double m = sphere_mass(radius, kDensity);
  p.add(0, x, radius, m, sphere_inertia(m, radius), m * 800.0, 273.0);
  p.v[0][0] = v[0];
  p.v[1][0] = v[1];
  p.omega[0] = omega;
  return p;
}

// A wall along y = 0 from x0 to x1, split into `pieces` collinear segments.
inline WallSet floor_wall(double x0, double x1, int pieces = 1, bool adiabatic = true,
                          double temperature = 0) {
  WallSet w;
  for (int k = 0; k <= pieces; ++k) w.vertices.push_back({{x0 + (x1 - x0) * k / pieces, 0.0}});
  std::vector<std::array<std::uint32_t, 2>> segs;
  for (int k = 0; k < pieces; ++k) {
    segs.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>(k + 1)});
  }
  WallProperties props;
  props.name = "floor";
  props.adiabatic = adiabatic;
  props.temperature = temperature;
  w.add_wall(props, segs);
  w.finalize();
  return w;
}

inline DemSettings settings(double dt, Vec2 gravity = {}) {
  DemSettings s;
  s.time_step = dt;
  s.skin = 0.25e-3;
  s.cell_size = 1.5e-3;
  s.gravity = gravity;
  s.particle_conductivity = 0.77;
  s.wall_conductivity = 0.77;
  return s;
}

inline ContactParameters contact(double e, double fs = 0.3, double fr = 0.0) {
  ContactParameters c;
  c.normal_stiffness = 1.0e4;
  c.restitution = e;
  c.sliding_friction = fs;
  c.rolling_friction = fr;
  return c;
}

}  // namespace ember::dem::test
