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

// Steps s until a contact that `count` counts has begun and ended (at most 1 ms of steps):
// its duration, from the first step that saw it to the last, plus one step.
double contact_duration(DemSolver& s, std::int64_t DemStatistics::*count) {
  double first = -1, last = -1;
  while (s.time() < 1e-3) {
    s.step();
    if (s.statistics().*count > 0) {
      if (first < 0) first = s.time();
      last = s.time();
    } else if (first >= 0) {
      break;
    }
  }
  return last - first + s.settings().time_step;
}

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
  const double duration = contact_duration(s, &DemStatistics::wall_contacts);
  return {s.particles().v[1][0] / v0, duration};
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

// Head-on impact of two spheres of one density, radii r1 (from the left) and r2, closing at
// 0.5 m/s: the rebound / impact speed, the contact time, the damped half period expected for
// m* = m1 m2 / (m1 + m2), and the momentum m1 v1 + m2 v2 after the impact less before.
struct ParticleImpact {
  double restitution, duration, expected_duration, momentum_change, momentum_scale;
};

ParticleImpact particle_impact(double e, double r1, double r2) {
  const double v0 = 0.5;
  const double m1 = sphere_mass(r1, test::kDensity), m2 = sphere_mass(r2, test::kDensity);
  const double meff = m1 * m2 / (m1 + m2);
  const double eta = LinearSpringDashpot::damping(LinearSpringDashpot::damping_ratio(e), meff, 1e4);
  const double dt = LinearSpringDashpot::contact_duration(1e4, 0, meff) / 1000;
  ParticleStore2 p;
  p.add(0, {{-r1 - 1e-5, 0}}, r1, m1, sphere_inertia(m1, r1), m1 * 800, 273);
  p.add(1, {{r2 + 1e-5, 0}}, r2, m2, sphere_inertia(m2, r2), m2 * 800, 273);
  p.v[0][0] = v0 / 2;
  p.v[0][1] = -v0 / 2;
  DemSolver s(settings(dt), LinearSpringDashpot(contact(e)), WallSet{}, std::move(p));
  const double duration = contact_duration(s, &DemStatistics::particle_contacts);
  const auto& q = s.particles();
  const std::size_t left = q.id[0] == 0 ? 0 : 1, right = 1 - left;
  return {(q.v[0][right] - q.v[0][left]) / v0, duration,
          LinearSpringDashpot::contact_duration(1e4, eta, meff),
          m1 * q.v[0][left] + m2 * q.v[0][right] - (m1 - m2) * v0 / 2, m1 * v0};
}

// Head-on impact of two equal particles, m* = m/2. Same expectations as the wall case.
TEST(ContactLaw, HeadOnParticleImpactRestitutionAndDuration) {
  for (double e : {0.1, 0.5, 0.9}) {
    const ParticleImpact r = particle_impact(e, kRadius, kRadius);
    EXPECT_NEAR(r.restitution, e, 0.005 * e) << "e = " << e;
    EXPECT_NEAR(r.duration, r.expected_duration, 0.01 * r.expected_duration) << "e = " << e;
  }
}

// Head-on impact of spheres of two sizes (radii r and r/2: masses 8:1), the pair loop's path
// for beds of more than one kind of pair. Expected as for equal spheres, with m* = m1 m2 /
// (m1 + m2), and the momentum kept to round-off (Newton's third law).
TEST(ContactLaw, HeadOnImpactOfUnequalSpheres) {
  const double e = 0.5;
  const ParticleImpact r = particle_impact(e, kRadius, 0.5 * kRadius);
  EXPECT_NEAR(r.restitution, e, 0.005 * e);
  EXPECT_NEAR(r.duration, r.expected_duration, 0.01 * r.expected_duration);
  EXPECT_NEAR(r.momentum_change, 0.0, 1e-12 * r.momentum_scale);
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

// An 84-face polygon of radius 20 mm centred at the origin: the paper's tube as the mesh draws it.
WallSet polygon_tube(double radius, int faces) {
  WallSet tube;
  tube.vertices.reserve(static_cast<std::size_t>(faces));
  for (int k = 0; k < faces; ++k) {
    const double phi = 2 * std::numbers::pi * k / faces;
    tube.vertices.push_back({{radius * std::cos(phi), radius * std::sin(phi)}});
  }
  std::vector<std::array<std::uint32_t, 2>> segs;
  segs.reserve(static_cast<std::size_t>(faces));
  for (int k = 0; k < faces; ++k) {
    segs.push_back({static_cast<std::uint32_t>(k), static_cast<std::uint32_t>((k + 1) % faces)});
  }
  WallProperties props;
  props.name = "tube";
  tube.add_wall(props, segs);
  tube.finalize();
  return tube;
}

// A particle released at rest at theta_0 from the top of a smooth cylinder moves on the circle
// of radius R_c = R + r with v^2 = c g R_c (cos theta_0 - cos theta) (c = 2 sliding without
// friction; c = 10/7 rolling without slip, I = 2/5 m r^2), leaves it where gravity can no longer
// hold it on the circle, g cos theta = v^2 / R_c, i.e. cos theta_s = c/(c+1) cos theta_0, then
// flies on a parabola. Returns the angle from the top at which it is one radius r away.
double angle_one_radius_away(double rc, double r, double theta0, double c, double g) {
  const double theta_s = std::acos(c / (c + 1) * std::cos(theta0));
  const double v_s = std::sqrt(c * g * rc * (std::cos(theta0) - std::cos(theta_s)));
  Vec2 x{{rc * std::sin(theta_s), rc * std::cos(theta_s)}};
  Vec2 v{{v_s * std::cos(theta_s), -v_s * std::sin(theta_s)}};
  while (norm(x) < rc + r) {
    x += 1e-7 * v;
    v[1] -= 1e-7 * g;
  }
  return std::atan2(x[0], x[1]);
}

struct OffTheTube {
  double angle;        // from the top, when one radius away from the tube
  double energy_loss;  // relative, by then
};

OffTheTube run_off_the_tube(double friction) {
  const double big_r = 0.02, g = 9.81, theta0 = 5.0 * std::numbers::pi / 180;
  const double rc = big_r + kRadius;
  const double m = sphere_mass(kRadius, test::kDensity);
  const double rest = rc - m * g * std::cos(theta0) / 1e4;  // resting overlap m g cos / k_n
  const Vec2 start{{rest * std::sin(theta0), rest * std::cos(theta0)}};
  DemSolver s(settings(1e-6, {{0, -g}}), LinearSpringDashpot(contact(0.5, friction)),
              polygon_tube(big_r, 84), one_particle(start, {{0, 0}}));
  auto energy = [&] {
    const auto& p = s.particles();
    return 0.5 * p.mass[0] * (p.v[0][0] * p.v[0][0] + p.v[1][0] * p.v[1][0]) +
           0.5 * p.inertia[0] * p.omega[0] * p.omega[0] + p.mass[0] * g * p.x[1][0];
  };
  const double e0 = energy();
  while (s.time() < 0.5 && norm(s.particles().position(0)) < rc + kRadius) s.step();
  const Vec2 away = s.particles().position(0);
  return {std::atan2(away[0], away[1]), (e0 - energy()) / std::abs(e0)};
}

// The 84-face tube acts as a smooth cylinder for a frictionless particle sliding off it: it
// gets one radius away where the smooth-cylinder particle does (within 1.5 degrees; over each
// vertex it hops by a few percent of its radius, the faceting of the polygon) and loses no
// energy to the vertices.
TEST(ContactLaw, PolygonalTubeActsAsSmoothCylinder) {
  const double expected =
      angle_one_radius_away(0.02 + kRadius, kRadius, 5.0 * std::numbers::pi / 180, 2.0, 9.81);
  const OffTheTube run = run_off_the_tube(0.0);
  EXPECT_NEAR(run.angle, expected, 1.5 * std::numbers::pi / 180)
      << "smooth cylinder: " << expected * 180 / std::numbers::pi << " deg, polygon "
      << run.angle * 180 / std::numbers::pi;
  EXPECT_LT(std::abs(run.energy_loss), 0.005);
}

// With friction high enough to roll without slip, the particle keeps its tangential spring from
// face to face (the history hand-over between wall features) and rolls off where a rolling
// sphere leaves a smooth cylinder, cos theta_s = 10/17 cos theta_0. Measured: 72.9 degrees
// against 75.9 for the smooth cylinder (70.1 without the hand-over); the rest is the faceting.
TEST(ContactLaw, RollingOffPolygonalTubeKeepsItsSpring) {
  const double expected = angle_one_radius_away(0.02 + kRadius, kRadius,
                                                5.0 * std::numbers::pi / 180, 10.0 / 7.0, 9.81);
  const OffTheTube run = run_off_the_tube(10.0);
  EXPECT_NEAR(run.angle, expected, 3.5 * std::numbers::pi / 180)
      << "smooth cylinder: " << expected * 180 / std::numbers::pi << " deg, polygon "
      << run.angle * 180 / std::numbers::pi;
  EXPECT_LT(run.energy_loss, 0.01);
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
