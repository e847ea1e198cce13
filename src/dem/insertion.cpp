#include "dem/insertion.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <random>
#include <unordered_map>

#include "core/error.hpp"

namespace ember::dem {

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

void insert_random(ParticleStore2& particles, std::int64_t count, const ParticleMaterial& material,
                   const InsertionRegion& region, const WallSet& walls,
                   const std::vector<std::array<Vec2, 2>>& domain, std::uint64_t seed,
                   std::int64_t first_id) {
  const double r = material.radius;
  const double mass = sphere_mass(r, material.density);
  const double inertia = sphere_inertia(mass, r);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(region.lo[0], region.hi[0]);
  std::uniform_real_distribution<double> uy(region.lo[1], region.hi[1]);

  // A hash grid of cell 2r: overlap candidates are in the 3x3 cells around.
  const double h = 2.0 * r;
  auto key = [&](int cx, int cy) {
    return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
  };
  std::unordered_map<std::int64_t, std::vector<Vec2>> grid;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const Vec2 p = particles.position(i);
    grid[key(static_cast<int>(std::floor(p[0] / h)), static_cast<int>(std::floor(p[1] / h)))]
        .push_back(p);
  }
  // Segments near the region only, for the wall clearance test.
  std::vector<std::array<Vec2, 2>> near;
  for (const auto& s : walls.segments) {
    const Vec2 a = walls.vertices[s[0]];
    const Vec2 b = walls.vertices[s[1]];
    if (std::max(a[0], b[0]) < region.lo[0] - r || std::min(a[0], b[0]) > region.hi[0] + r ||
        std::max(a[1], b[1]) < region.lo[1] - r || std::min(a[1], b[1]) > region.hi[1] + r) {
      continue;
    }
    near.push_back({a, b});
  }

  particles.reserve(particles.size() + static_cast<std::size_t>(count));
  const std::int64_t max_attempts = 200 * count + 10000;
  std::int64_t inserted = 0;
  std::int64_t attempts = 0;
  while (inserted < count) {
    if (++attempts > max_attempts) {
      throw InputError(fmt::format(
          "fill: inserted only {} of {} particles into the region [{}, {}] x [{}, {}] m after {} "
          "attempts; enlarge fill.region or lower fill.count",
          inserted, count, region.lo[0], region.hi[0], region.lo[1], region.hi[1], attempts - 1));
    }
    const Vec2 p{{ux(rng), uy(rng)}};
    const int cx = static_cast<int>(std::floor(p[0] / h));
    const int cy = static_cast<int>(std::floor(p[1] / h));
    bool ok = true;
    for (int oy = -1; oy <= 1 && ok; ++oy) {
      for (int ox = -1; ox <= 1 && ok; ++ox) {
        const auto it = grid.find(key(cx + ox, cy + oy));
        if (it == grid.end()) continue;
        for (const Vec2& q : it->second) {
          if (dot(p - q, p - q) < 4.0 * r * r) {
            ok = false;
            break;
          }
        }
      }
    }
    if (!ok) continue;
    for (const auto& s : near) {
      if (distance_to_segment(s[0], s[1], p) < r) {
        ok = false;
        break;
      }
    }
    if (!ok || !inside_segments(p, domain)) continue;
    grid[key(cx, cy)].push_back(p);
    particles.add(first_id + inserted, p, r, mass, inertia, mass * material.heat_capacity,
                  material.temperature);
    ++inserted;
  }
}

SettleResult settle(DemSolver& solver, double threshold, double max_time, std::int64_t check_every,
                    const std::function<void(const SettleResult&)>& progress,
                    const SettleResult* so_far) {
  const auto n = static_cast<double>(std::max<std::size_t>(1, solver.particles().size()));
  SettleResult result;
  if (so_far) {
    result = *so_far;
    // Stopped at the check that ended the settling: nothing is left to do.
    if (result.settled || result.time >= max_time) return result;
  } else {
    result.start_time = solver.time();
    // "Falls below": freshly inserted particles start at rest, so the energy must first have
    // risen above the threshold (the fall) before its drop counts as settled.
    result.peak_kinetic_energy = solver.kinetic_energy() / n;
  }
  while (true) {
    solver.advance(check_every);
    result.steps += check_every;
    result.time = solver.time() - result.start_time;
    result.mean_kinetic_energy = solver.kinetic_energy() / n;
    result.peak_kinetic_energy = std::max(result.peak_kinetic_energy, result.mean_kinetic_energy);
    if (result.mean_kinetic_energy < threshold && result.peak_kinetic_energy >= threshold) {
      result.settled = true;
    }
    if (progress) progress(result);
    if (result.settled || result.time >= max_time) return result;
  }
}

}  // namespace ember::dem
