// Filling a bed: random insertion of particles without overlap (the paper's "randomly putting
// particles into the bed"), then settling under gravity.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "dem/dem_solver.hpp"
#include "dem/particle_store.hpp"
#include "dem/walls.hpp"

namespace ember::dem {

struct InsertionRegion {
  Vec2 lo{}, hi{};  // box of the centres' allowed positions, before the wall clearance [m]
};

struct ParticleMaterial {
  double radius = 0;         // [m]
  double density = 0;        // [kg/m3]
  double heat_capacity = 0;  // specific [J/kg/K]
  double temperature = 0;    // initial [K]
};

// Solid-sphere properties (DESIGN.md: spheres moving in a plane).
double sphere_mass(double radius, double density);  // rho 4/3 pi r^3
double sphere_inertia(double mass, double radius);  // 2/5 m r^2 = m d^2 / 10

// Adds `count` particles with uniformly random centres in `region`, none overlapping another,
// each at least its radius from every wall segment and inside `domain` (closed boundary
// segments, even-odd rule). Deterministic for a given seed. Throws ember::InputError when the
// region cannot take that many (random sequential insertion jams near 0.55 area fraction).
void insert_random(ParticleStore2& particles, std::int64_t count, const ParticleMaterial& material,
                   const InsertionRegion& region, const WallSet& walls,
                   const std::vector<std::array<Vec2, 2>>& domain, std::uint64_t seed,
                   std::int64_t first_id = 0);

struct SettleResult {
  bool settled = false;
  double time = 0;                 // simulated settling time [s]
  double mean_kinetic_energy = 0;  // per particle, at the end [J]
  std::int64_t steps = 0;
  double start_time = 0;           // solver time when the settling began [s]
  double peak_kinetic_energy = 0;  // largest mean kinetic energy per particle so far [J]
};

// Steps `solver` until the mean kinetic energy per particle falls below `threshold` (having been
// above it: the particles must first fall), checking
// every `check_every` steps, or until `max_time` has passed. `progress` is called at each check.
// `so_far`, when given, is the progress of a settling stopped at a check (a checkpoint written
// while filling): it goes on from there as if it had not stopped.
SettleResult settle(DemSolver& solver, double threshold, double max_time,
                    std::int64_t check_every = 200,
                    const std::function<void(const SettleResult&)>& progress = {},
                    const SettleResult* so_far = nullptr);

}  // namespace ember::dem
