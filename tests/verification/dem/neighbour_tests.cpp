// The neighbour search (cells + Verlet lists with a skin) must find every contact, and the
// threads must not change the results.
#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>
#include <cmath>

#include "dem_test_util.hpp"

namespace ember::dem {
namespace {

// A closed box [0, w] x [0, h] as one wall.
WallSet box(double w, double h) {
  WallSet walls;
  walls.vertices = {{{0, 0}}, {{w, 0}}, {{w, h}}, {{0, h}}};
  WallProperties props;
  props.name = "box";
  walls.add_wall(props, {{0, 1}, {1, 2}, {2, 3}, {3, 0}});
  walls.finalize();
  return walls;
}

DemSolver falling_bed(std::int64_t count, double w = 0.03, double h = 0.06) {
  WallSet walls = box(w, h);
  std::vector<std::array<Vec2, 2>> domain;
  for (const auto& s : walls.segments)
    domain.push_back({walls.vertices[s[0]], walls.vertices[s[1]]});
  ParticleStore2 p;
  ParticleMaterial mat{test::kRadius, test::kDensity, 800, 273};
  insert_random(p, count, mat, {{{0, 0}}, {{w, h}}}, walls, domain, 7);
  // Random velocities so that the lists are rebuilt often and contacts come and go.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.v[0][i] = 0.3 * std::sin(1.7 * static_cast<double>(i));
    p.v[1][i] = 0.3 * std::cos(2.3 * static_cast<double>(i));
    p.temperature[i] = 273 + 100 * (p.x[1][i] / h);
  }
  return DemSolver(test::settings(5e-6, {{0, -9.81}}),
                   LinearSpringDashpot(test::contact(0.9, 0.3, 5e-5)), std::move(walls),
                   std::move(p));
}

// Brute force over all pairs gives the contact count that the lists must reproduce.
TEST(NeighbourSearch, FindsEveryContactAfterManyRebuilds) {
  DemSolver s = falling_bed(600);
  for (int block = 0; block < 10; ++block) {
    s.advance(500);
    const auto& p = s.particles();
    std::int64_t brute = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const double dx = p.x[0][i] - p.x[0][j], dy = p.x[1][i] - p.x[1][j];
        const double rs = p.radius[i] + p.radius[j];
        if (dx * dx + dy * dy < rs * rs) ++brute;
      }
    }
    EXPECT_EQ(s.statistics().particle_contacts, brute) << "after step " << s.step_count();
  }
  EXPECT_GT(s.statistics().rebuilds, 10);
  EXPECT_LT(s.statistics().rebuilds, s.step_count());
}

// Results are bit-identical on 1 and 2 threads (each particle's loads summed in a fixed order).
// 3,000 particles: above the size where the loops go parallel.
TEST(NeighbourSearch, BitIdenticalOnOneAndTwoThreads) {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    DemSolver s = falling_bed(3000, 0.06, 0.1);
    s.advance(3000);
    return s.particles();
  };
  const int saved = omp_get_max_threads();
  const ParticleStore2 a = run(1);
  const ParticleStore2 b = run(2);
  omp_set_num_threads(saved);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.id, b.id);
  for (int k = 0; k < 2; ++k) {
    EXPECT_EQ(a.x[k], b.x[k]);
    EXPECT_EQ(a.v[k], b.v[k]);
  }
  EXPECT_EQ(a.omega, b.omega);
  EXPECT_EQ(a.temperature, b.temperature);
}

// Total energy of the bed (particle enthalpy) only changes through walls: with adiabatic walls,
// contact conduction conserves sum C T to round-off.
TEST(NeighbourSearch, ContactConductionConservesEnthalpy) {
  DemSolver s = falling_bed(800);
  auto enthalpy = [&] {
    double e = 0;
    for (std::size_t i = 0; i < s.particles().size(); ++i) {
      e += s.particles().heat_capacity[i] * s.particles().temperature[i];
    }
    return e;
  };
  const double before = enthalpy();
  s.advance(4000);
  EXPECT_NEAR(enthalpy(), before, 1e-12 * before);
}

}  // namespace
}  // namespace ember::dem

namespace ember::dem {
namespace {

// Contact histories saved from a running bed and given to a new solver on the same particles
// (with their loads) come back unchanged, and the resumed bed goes on bit for bit as the
// uninterrupted one.
TEST(NeighbourSearch, ContactHistoriesSurviveARestart) {
  DemSolver s = falling_bed(800);
  s.advance(20000);  // 0.1 s: the particles have fallen into a bed
  const DemSolver::ContactHistories saved = s.contact_histories();
  ASSERT_GT(saved.pair_first.size(), 100U);
  ASSERT_GT(saved.wall_particle.size(), 10U);
  DemSolver t(s.settings(), LinearSpringDashpot(test::contact(0.9, 0.3, 5e-5)), s.walls(),
              s.particles(), s.time(), &saved);
  const DemSolver::ContactHistories back = t.contact_histories();
  EXPECT_EQ(back.pair_first, saved.pair_first);
  EXPECT_EQ(back.pair_second, saved.pair_second);
  EXPECT_EQ(back.wall_feature, saved.wall_feature);
  EXPECT_EQ(back.pair_tx, saved.pair_tx);
  EXPECT_EQ(back.pair_roll, saved.pair_roll);
  EXPECT_EQ(back.wall_ty, saved.wall_ty);
  EXPECT_EQ(back.wall_roll, saved.wall_roll);
  // The saving run rebuilds its lists at the next step, as the resumed one does: bit for bit.
  s.particles_changed();
  s.advance(3000);
  t.advance(3000);
  EXPECT_EQ(t.particles().id, s.particles().id);
  EXPECT_EQ(t.particles().x[0], s.particles().x[0]);
  EXPECT_EQ(t.particles().x[1], s.particles().x[1]);
  EXPECT_EQ(t.particles().omega, s.particles().omega);
  EXPECT_EQ(t.particles().temperature, s.particles().temperature);
}

// A rebuild carries the histories over through the re-sort's permutation, from the lists
// themselves (DemSolver::carry_histories); a resumed solver's first rebuild finds them by
// particle ids. While the particles fall into a bed (pairs then change the particle they are
// listed under, and the history its sign), one bed rebuilds its lists every step by the one,
// and a copy resumed from its own saved state every step by the other: the two go on bit for
// bit (reference: the id-keyed hand-over, checked against the saved histories above).
TEST(NeighbourSearch, HistoriesCarriedByTheListsMatchThoseKeyedByIds) {
  DemSolver s = falling_bed(800);
  s.advance(3000);
  DemSolver t = s;
  for (int step = 0; step < 3000; ++step) {
    const DemSolver::ContactHistories saved = t.contact_histories();
    t = DemSolver(t.settings(), LinearSpringDashpot(test::contact(0.9, 0.3, 5e-5)), t.walls(),
                  t.particles(), t.time(), &saved);
    s.particles_changed();
    s.advance(1);
    t.advance(1);
  }
  EXPECT_EQ(t.particles().id, s.particles().id);
  EXPECT_EQ(t.particles().x[0], s.particles().x[0]);
  EXPECT_EQ(t.particles().x[1], s.particles().x[1]);
  EXPECT_EQ(t.particles().omega, s.particles().omega);
  const DemSolver::ContactHistories a = s.contact_histories(), b = t.contact_histories();
  EXPECT_EQ(a.pair_first, b.pair_first);
  EXPECT_EQ(a.pair_tx, b.pair_tx);
  EXPECT_EQ(a.pair_roll, b.pair_roll);
  EXPECT_EQ(a.wall_tx, b.wall_tx);
}

// A step done in parts (DemSolver::step with a stop, as the coupled step's DEM does once the
// gas is done): with the stop always set, every call does one part (the drift; one band of
// cell rows per thread; the walls and the second half kick) and the steps come out the same to
// the bit as whole ones, rebuilds included. Reference: the whole steps of DemSolver::step().
TEST(NeighbourSearch, StepInPartsGivesTheBitsOfWholeSteps) {
  DemSolver whole = falling_bed(2500, 0.05, 0.08);  // above the size that runs on threads
  whole.advance(200);
  DemSolver parts = whole;
  const std::atomic<bool> stop{true};
  std::int64_t calls = 0;
  for (int step = 0; step < 300; ++step) {
    whole.step();
    while (!parts.step(&stop)) {
      ASSERT_TRUE(parts.step_pending());
      ++calls;
    }
    ASSERT_FALSE(parts.step_pending());
  }
  EXPECT_GT(calls, 300 * 4);  // the drift, and at least two bands of each parity, each alone
  EXPECT_GT(whole.statistics().rebuilds, 2);
  EXPECT_EQ(parts.statistics().rebuilds, whole.statistics().rebuilds);
  EXPECT_EQ(parts.statistics().particle_contacts, whole.statistics().particle_contacts);
  EXPECT_EQ(parts.particles().id, whole.particles().id);
  EXPECT_EQ(parts.particles().x[0], whole.particles().x[0]);
  EXPECT_EQ(parts.particles().x[1], whole.particles().x[1]);
  EXPECT_EQ(parts.particles().v[0], whole.particles().v[0]);
  EXPECT_EQ(parts.particles().omega, whole.particles().omega);
  EXPECT_EQ(parts.particles().temperature, whole.particles().temperature);
  EXPECT_EQ(parts.particles().force[1], whole.particles().force[1]);
}

}  // namespace
}  // namespace ember::dem
