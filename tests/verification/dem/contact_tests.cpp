// Analytic checks of the contact law (Eqs. 5-12) through the full DEM driver.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.hpp"

namespace ember::dem {
namespace {

using test::contact;
using test::floor_wall;
using test::kRadius;
using test::one_particle;
using test::settings;

// Runs a head-on impact and returns {rebound/impact speed, contact duration}.
struct Impact {
  double restitution;
  double duration;
};

Impact wall_impact(double e, int pieces, double x_hit) {
  const double v0 = 0.5;
  const double m = sphere_mass(kRadius, test::kDensity);
  const double tc = LinearSpringDashpot::contact_duration(1e4, 0, m);
  DemSolver s(settings(tc / 1000), LinearSpringDashpot(contact(e)), floor_wall(-0.01, 0.01, pieces),
              one_particle({{x_hit, kRadius + 1e-5}}, {{0, -v0}}));
  double first = -1, last = -1;
  while (s.time() < 1e-3) {
    s.step();
    if (s.statistics().wall_contacts > 0) {
      if (first < 0) first = s.time();
      last = s.time();
    } else if (first >= 0) {
      break;
    }
  }
  return {s.particles().v[1][0] / v0, last - first + s.settings().time_step};
}

// Head-on particle-wall impact. Expected: rebound/impact speed = e (the damping of
// linear_spring_dashpot.hpp is built for it), contact time = pi / sqrt(k/m* - (eta/2m*)^2)
// (damped half-period of the linear oscillator), m* = m for a wall.
TEST(ContactLaw, HeadOnWallImpactRestitutionAndDuration) {
  for (double e : {0.1, 0.5, 0.9}) {
    const Impact hit = wall_impact(e, 1, 0.0);
    const double m = sphere_mass(kRadius, test::kDensity);
    const double eta = LinearSpringDashpot::damping(LinearSpringDashpot::damping_ratio(e), m, 1e4);
    const double tc = LinearSpringDashpot::contact_duration(1e4, eta, m);
    EXPECT_NEAR(hit.restitution, e, 0.005 * e) << "e = " << e;
    EXPECT_NEAR(hit.duration, tc, 0.01 * tc) << "e = " << e;
  }
}

// A wall made of collinear segments, hit exactly on a shared vertex, must act as one plane:
// the same rebound as a single segment (no double contact at the vertex).
TEST(ContactLaw, SegmentedWallHitOnVertexActsAsOnePlane) {
  const Impact single = wall_impact(0.5, 1, 0.0);
  const Impact on_vertex = wall_impact(0.5, 2, 0.0);
  const Impact near_vertex = wall_impact(0.5, 2, 0.2 * kRadius);
  EXPECT_NEAR(on_vertex.restitution, single.restitution, 1e-9);
  EXPECT_NEAR(near_vertex.restitution, single.restitution, 1e-9);
}

// Head-on impact of two equal particles, m* = m/2. Same expectations as the wall case.
TEST(ContactLaw, HeadOnParticleImpactRestitutionAndDuration) {
  for (double e : {0.1, 0.5, 0.9}) {
    const double v0 = 0.5;
    const double m = sphere_mass(kRadius, test::kDensity);
    const double meff = 0.5 * m;
    const double eta =
        LinearSpringDashpot::damping(LinearSpringDashpot::damping_ratio(e), meff, 1e4);
    const double tc = LinearSpringDashpot::contact_duration(1e4, eta, meff);
    const double dt = LinearSpringDashpot::contact_duration(1e4, 0, meff) / 1000;
    ParticleStore2 p;
    p.add(0, {{-kRadius - 1e-5, 0}}, kRadius, m, sphere_inertia(m, kRadius), m * 800, 273);
    p.add(1, {{kRadius + 1e-5, 0}}, kRadius, m, sphere_inertia(m, kRadius), m * 800, 273);
    p.v[0][0] = v0 / 2;
    p.v[0][1] = -v0 / 2;
    DemSolver s(settings(dt), LinearSpringDashpot(contact(e)), WallSet{}, std::move(p));
    double first = -1, last = -1;
    while (s.time() < 1e-3) {
      s.step();
      if (s.statistics().particle_contacts > 0) {
        if (first < 0) first = s.time();
        last = s.time();
      } else if (first >= 0) {
        break;
      }
    }
    const auto& q = s.particles();
    const double id0 = q.id[0] == 0 ? 0 : 1;
    const double rel =
        q.v[0][static_cast<std::size_t>(1 - id0)] - q.v[0][static_cast<std::size_t>(id0)];
    EXPECT_NEAR(rel / v0, e, 0.005 * e) << "e = " << e;
    EXPECT_NEAR(last - first + s.settings().time_step, tc, 0.01 * tc) << "e = " << e;
  }
}

// A sphere set sliding without spin on a flat wall: Coulomb friction mu m g decelerates it and
// spins it up until it rolls; then v = 5/7 v0, reached after 2 v0 / (7 mu g)
// (classical result for a solid sphere, e.g. Goldstein; I = 2/5 m r^2).
TEST(ContactLaw, SlidingSphereEndsRollingAtFiveSevenths) {
  const double v0 = 0.2, mu = 0.3, g = 9.81;
  const double m = sphere_mass(kRadius, test::kDensity);
  const double rest = kRadius - m * g / 1e4;  // resting overlap m g / k_n
  DemSolver s(settings(1e-6, {{0, -g}}), LinearSpringDashpot(contact(0.9, mu)),
              floor_wall(-0.1, 0.2), one_particle({{0, rest}}, {{v0, 0}}));
  double t_roll = -1;
  while (s.time() < 0.05) {
    s.step();
    const auto& p = s.particles();
    const double slip = p.v[0][0] + p.omega[0] * kRadius;  // contact-point velocity
    if (t_roll < 0 && std::abs(slip) < 1e-3 * v0) t_roll = s.time();
  }
  EXPECT_NEAR(s.particles().v[0][0], 5.0 / 7.0 * v0, 0.005 * v0);
  const double t_expected = 2 * v0 / (7 * mu * g);
  EXPECT_NEAR(t_roll, t_expected, 0.02 * t_expected);
}

// Rolling friction: a sphere rolling on a flat wall meets the limiting torque f_r m g (Eq. 11,
// torque at its limit). Rolling without slip, (m + I/r^2) a = -f_r m g / r gives a constant
// deceleration 5 f_r g / (7 r) and a stop after t = 7 r v0 / (5 f_r g).
TEST(ContactLaw, RollingFrictionStopsSphereInPredictedTime) {
  const double v0 = 0.05, fr = 5e-5, g = 9.81;
  const double m = sphere_mass(kRadius, test::kDensity);
  const double rest = kRadius - m * g / 1e4;
  DemSolver s(settings(2e-6, {{0, -g}}), LinearSpringDashpot(contact(0.9, 0.3, fr)),
              floor_wall(-0.1, 0.2), one_particle({{0, rest}}, {{v0, 0}}, -v0 / kRadius));
  const double t_expected = 7 * kRadius * v0 / (5 * fr * g);
  double t_stop = -1;
  while (s.time() < 2 * t_expected) {
    s.step();
    if (s.particles().v[0][0] <= 0) {
      t_stop = s.time();
      break;
    }
  }
  EXPECT_NEAR(t_stop, t_expected, 0.02 * t_expected);
}

// Eq. 36: a tenth of T_s = 2 pi sqrt(m/k_n).
TEST(ContactLaw, LargestStableStepIsTenthOfOscillationPeriod) {
  const double m = 1.361e-6, k = 1e4;
  EXPECT_DOUBLE_EQ(largest_stable_time_step(m, k), 0.2 * std::numbers::pi * std::sqrt(m / k));
}

// The registry refuses an unknown law and lists the valid ones.
TEST(ContactLaw, UnknownModelNamesValidOnes) {
  try {
    (void)make_contact_model("hertz", contact(0.9));
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_STREQ(e.what(), "unknown contact model 'hertz'; allowed: linear_spring_dashpot");
  }
}

}  // namespace
}  // namespace ember::dem
