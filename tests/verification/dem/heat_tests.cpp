// Contact conduction (Eqs. 13-17) against the lumped two-body solution.
#include <gtest/gtest.h>

#include <cmath>

#include "dem_test_util.hpp"

namespace ember::dem {
namespace {

using test::kRadius;

// Two touching particles held in place: C1 dT1/dt = H (T2 - T1), C2 dT2/dt = H (T1 - T2), so
// T1 - T2 decays as exp(-t/tau), tau = 1 / (H (1/C1 + 1/C2)), H = 2 a k (Eq. 15) with a the
// radius of the circle where the spheres intersect. Different sizes check the lens formula.
TEST(ContactHeat, TwoHeldParticlesRelaxWithLumpedTimeConstant) {
  const double r1 = kRadius, r2 = 0.7e-3, k = 0.77;
  const double dist = r1 + r2 - 2e-5;
  ParticleStore2 p;
  const double m1 = sphere_mass(r1, test::kDensity), m2 = sphere_mass(r2, test::kDensity);
  p.add(0, {{0, 0}}, r1, m1, sphere_inertia(m1, r1), m1 * 800, 373);
  p.add(1, {{dist, 0}}, r2, m2, sphere_inertia(m2, r2), m2 * 800, 273);
  const double l1 = (dist * dist + r1 * r1 - r2 * r2) / (2 * dist);
  const double a = std::sqrt(r1 * r1 - l1 * l1);
  const double tau = 1.0 / (2 * a * k * (1 / (m1 * 800) + 1 / (m2 * 800)));
  DemSettings settings = test::settings(tau / 2000);
  settings.cell_size = 2 * r2 + settings.skin;
  DemSolver s(settings, LinearSpringDashpot(test::contact(0.9)), WallSet{}, std::move(p));
  s.frozen.assign(2, 1);
  s.advance(2000);
  const auto& q = s.particles();
  const std::size_t i0 = q.id[0] == 0 ? 0 : 1;
  const double diff = q.temperature[i0] - q.temperature[1 - i0];
  EXPECT_NEAR(diff / 100.0, std::exp(-1.0), 0.01 * std::exp(-1.0));
  // Energy is conserved: C1 T1 + C2 T2 unchanged.
  const double energy =
      q.heat_capacity[0] * q.temperature[0] + q.heat_capacity[1] * q.temperature[1];
  EXPECT_NEAR(energy, m1 * 800 * 373 + m2 * 800 * 273, 1e-9 * energy);
}

// A held particle on a wall at T_w: C dT/dt = H_pw (T_w - T), H_pw = 2 a k_pw with
// a^2 = r^2 - dist^2 (Eq. 17, sphere against a plane): exponential approach with tau = C / H_pw.
// The wall's heat flow into the particles is reported per wall (Eq. 16 summed).
TEST(ContactHeat, HeldParticleOnHotWallApproachesWallTemperature) {
  const double overlap = 1e-5, k = 0.77;
  const double m = sphere_mass(kRadius, test::kDensity);
  const double dist = kRadius - overlap;
  const double h_pw = 2 * std::sqrt(kRadius * kRadius - dist * dist) * k;
  const double tau = m * 800 / h_pw;
  DemSolver s(test::settings(tau / 2000), LinearSpringDashpot(test::contact(0.9)),
              test::floor_wall(-0.01, 0.01, 1, false, 373.0),
              test::one_particle({{0, dist}}, {{0, 0}}));
  s.frozen.assign(1, 1);
  EXPECT_NEAR(s.wall_heat_rate(0), h_pw * 100.0, 1e-9 * h_pw * 100);
  s.advance(2000);
  const double left = 373.0 - s.particles().temperature[0];
  EXPECT_NEAR(left / 100.0, std::exp(-1.0), 0.01 * std::exp(-1.0));
  // The wall's reported heat flow is what the particle received in the last step.
  EXPECT_EQ(s.wall_heat_rate(0), s.particles().heat_rate[0]);
}

// An adiabatic wall passes no heat.
TEST(ContactHeat, AdiabaticWallPassesNoHeat) {
  DemSolver s(test::settings(1e-6), LinearSpringDashpot(test::contact(0.9)),
              test::floor_wall(-0.01, 0.01, 1, true, 373.0),
              test::one_particle({{0, kRadius - 1e-5}}, {{0, 0}}));
  s.frozen.assign(1, 1);
  s.advance(100);
  EXPECT_EQ(s.particles().temperature[0], 273.0);
  EXPECT_EQ(s.wall_heat_rate(0), 0.0);
}

}  // namespace
}  // namespace ember::dem
