#include "app/bench_dem.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <random>

#include "app/case_setup.hpp"
#include "core/timer.hpp"
#include "io/contact_history.hpp"
#include "io/restart.hpp"

namespace ember::app {
namespace {

double resident_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(sysconf(_SC_PAGESIZE));
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Measurement {
  double rate = 0;      // particle-steps per second, median
  double contacts = 0;  // particle-particle contacts per particle
  double steps_per_rebuild = 0;
};

Measurement measure(dem::DemSolver& solver, std::int64_t steps, int repeats) {
  std::vector<double> rates;
  const std::int64_t rebuilds0 = solver.statistics().rebuilds;
  double contacts = 0;
  for (int r = 0; r < repeats; ++r) {
    Stopwatch sw;
    solver.advance(steps);
    rates.push_back(static_cast<double>(solver.particles().size()) * static_cast<double>(steps) /
                    sw.seconds());
    contacts += static_cast<double>(solver.statistics().particle_contacts);
  }
  Measurement m;
  m.rate = median(rates);
  m.contacts = contacts / repeats / static_cast<double>(solver.particles().size());
  const auto rebuilds = solver.statistics().rebuilds - rebuilds0;
  m.steps_per_rebuild = rebuilds > 0
                            ? static_cast<double>(steps * repeats) / static_cast<double>(rebuilds)
                            : INFINITY;
  return m;
}

InitialState packed_bed(const BenchDemOptions& o, const CaseSetup& setup) {
  if (!std::filesystem::exists(o.bed)) {
    std::cout << fmt::format("filling the bed of {} (once; cached in {})\n", o.case_file.string(),
                             o.bed.string());
    dem::DemSolver solver = make_solver(setup, initial_state(setup));
    const auto& f = *setup.config.fill;
    const auto r = dem::settle(solver, f.settle_kinetic_energy, f.max_time, 200);
    std::cout << fmt::format("settled: {} after {:.3f} s\n", r.settled, r.time);
    if (!o.bed.parent_path().empty()) std::filesystem::create_directories(o.bed.parent_path());
    io::write_restart(o.bed, solver.particles(), {solver.time(), solver.step_count(), "bench", ""},
                      io::resume_extras(solver));
  }
  io::RestartData r = io::read_restart(o.bed);
  InitialState state{std::move(r.particles), 0.0, std::nullopt};
  state.histories = io::resume_state_from(r.extras, state.particles, o.bed.string());
  return state;
}

// Index of the wall whose segments lie lowest: the distributor.
std::size_t bottom_wall(const dem::WallSet& w) {
  std::vector<double> sum(w.walls.size(), 0), count(w.walls.size(), 0);
  for (std::size_t s = 0; s < w.segments.size(); ++s) {
    sum[w.segment_wall[s]] += w.vertices[w.segments[s][0]][1] + w.vertices[w.segments[s][1]][1];
    count[w.segment_wall[s]] += 2;
  }
  std::size_t best = 0;
  for (std::size_t k = 0; k < sum.size(); ++k) {
    if (count[k] > 0 && sum[k] / count[k] < sum[best] / count[best]) best = k;
  }
  return best;
}

// The walls with `floor` oscillating vertically (amplitude a, frequency f). Where the floor
// meets another wall, that wall gets a static skirt reaching 2a below the corner, so that the
// gap the floor opens when it moves down is closed (as LAMMPS's infinite wall planes are).
dem::WallSet vibrating_floor(const dem::WallSet& walls, std::size_t floor, double a, double f) {
  dem::WallSet w = walls;
  w.walls[floor].oscillation_amplitude = {{0, a}};
  w.walls[floor].oscillation_frequency = f;
  std::vector<std::array<std::uint32_t, 2>> skirts;
  const auto corners_end = static_cast<std::uint32_t>(w.vertices.size());
  for (std::uint32_t v = 0; v < corners_end; ++v) {
    bool on_floor = false, on_other = false;
    for (std::uint32_t k = w.vertex_segment_offsets[v]; k < w.vertex_segment_offsets[v + 1]; ++k) {
      (w.segment_wall[w.vertex_segments[k]] == floor ? on_floor : on_other) = true;
    }
    if (!(on_floor && on_other)) continue;
    w.vertices.push_back(w.vertices[v] + Vec2{{0, -2 * a}});
    skirts.push_back({v, static_cast<std::uint32_t>(w.vertices.size() - 1)});
  }
  dem::WallProperties skirt;
  skirt.name = "skirt";
  if (!skirts.empty()) w.add_wall(skirt, skirts);
  w.finalize();
  return w;
}

int bench_scaling(const BenchDemOptions& o) {
  std::cout << "DEM cost per particle-step against bed size (2D box, d = 1 mm, area fraction "
               "0.5, random velocities 0.1 m/s, no gravity)\n";
  std::cout << fmt::format("{:>10} {:>8} {:>16} {:>12}\n", "particles", "threads", "part-steps/s",
                           "ns/part-step");
  for (std::int64_t n : {10000LL, 100000LL, 1000000LL}) {
    const double d = 1e-3, spacing = d / std::sqrt(0.5 * 4 / M_PI);  // area fraction 0.5
    const auto side = static_cast<std::int64_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    const double w = static_cast<double>(side) * spacing;
    dem::WallSet walls;
    walls.vertices = {{{0, 0}}, {{w, 0}}, {{w, w}}, {{0, w}}};
    dem::WallProperties props;
    props.name = "box";
    walls.add_wall(props, {{0, 1}, {1, 2}, {2, 3}, {3, 0}});
    walls.finalize();
    dem::ParticleStore2 p;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    const double m = dem::sphere_mass(d / 2, 2600);
    for (std::int64_t k = 0; k < n; ++k) {
      const std::int64_t column = k % side, row = k / side;  // square lattice, jittered
      const double x = (static_cast<double>(column) + 0.5) * spacing + 0.1 * d * u(rng);
      const double y = (static_cast<double>(row) + 0.5) * spacing + 0.1 * d * u(rng);
      p.add(k, {{x, y}}, d / 2, m, dem::sphere_inertia(m, d / 2), m * 800, 273);
      p.v[0].back() = 0.1 * u(rng);
      p.v[1].back() = 0.1 * u(rng);
    }
    dem::DemSettings s;
    s.time_step = 5e-6;
    s.skin = 0.25 * d;
    s.cell_size = 1.25 * d;
    s.particle_conductivity = s.wall_conductivity = 0.77;
    dem::ContactParameters c;
    c.normal_stiffness = 1e4;
    c.restitution = 0.9;
    c.sliding_friction = 0.3;
    for (int t : o.threads) {
      omp_set_num_threads(t);
      dem::DemSolver solver(s, dem::LinearSpringDashpot(c), walls, p);
      solver.advance(50);
      const std::int64_t steps = std::max<std::int64_t>(20, 20000000 / n);
      const Measurement r = measure(solver, steps, o.repeats);
      std::cout << fmt::format("{:>10} {:>8} {:>16.4g} {:>12.1f}\n", n, t, r.rate, 1e9 / r.rate);
    }
  }
  return 0;
}

}  // namespace

int bench_dem(const BenchDemOptions& o) {
  if (o.scaling) return bench_scaling(o);
  CaseSetup setup = prepare_case(o.case_file);
  const InitialState bed = packed_bed(o, setup);
  const std::size_t bottom = bottom_wall(setup.walls);
  std::cout << fmt::format(
      "DEM benchmark: {} particles of {} (bed {}), dt = {:g} s, skin = {:g} m, k_n = {:g} N/m; "
      "{} steps x {} repeats, median\n",
      bed.particles.size(), o.case_file.string(), o.bed.string(), setup.settings.time_step,
      setup.settings.skin, setup.contact.normal_stiffness, o.steps, o.repeats);

  auto solver_for = [&](const dem::WallSet& walls, const dem::ContactParameters& contact,
                        const InitialState& state) {
    return dem::DemSolver(
        setup.settings, dem::make_contact_model(setup.config.contact.model, contact), walls,
        state.particles, state.time, state.histories ? &*state.histories : nullptr);
  };

  // Memory: resident set growth from building the solver on the bed.
  double bytes_per_particle = 0;
  {
    const double before = resident_bytes();
    dem::DemSolver solver = solver_for(setup.walls, setup.contact, bed);
    solver.advance(10);
    bytes_per_particle = (resident_bytes() - before) / static_cast<double>(bed.particles.size());
  }

  // The agitated bed: bottom wall vibrating 2 mm at 50 Hz, run 0.2 s so the bed is dilute.
  const dem::WallSet agitated_walls = vibrating_floor(setup.walls, bottom, 0.002, 50.0);
  InitialState agitated_bed;
  const auto wants = [&](const std::string& state) {
    return std::find(o.states.begin(), o.states.end(), state) != o.states.end();
  };
  if (wants("agitated")) {
    omp_set_num_threads(*std::max_element(o.threads.begin(), o.threads.end()));
    dem::DemSolver warm = solver_for(agitated_walls, setup.contact, bed);
    warm.advance(static_cast<std::int64_t>(0.2 / setup.settings.time_step));
    agitated_bed = {warm.particles(), warm.time(), warm.contact_histories()};
  }

  std::cout << fmt::format("{:>9} {:>8} {:>8} {:>16} {:>12} {:>18}\n", "state", "rolling",
                           "threads", "part-steps/s", "contacts/p", "steps/rebuild");
  for (const bool agitated : {false, true}) {
    const std::string state = agitated ? "agitated" : "rest";
    if (!wants(state)) continue;
    for (const bool rolling : {false, true}) {
      dem::ContactParameters contact = setup.contact;
      if (!rolling) contact.rolling_friction = 0;
      for (int t : o.threads) {
        omp_set_num_threads(t);
        dem::DemSolver solver = solver_for(agitated ? agitated_walls : setup.walls, contact,
                                           agitated ? agitated_bed : bed);
        solver.advance(100);
        const Measurement m = measure(solver, o.steps, o.repeats);
        std::cout << fmt::format("{:>9} {:>8} {:>8} {:>16.4g} {:>12.3f} {:>18.1f}\n", state,
                                 rolling ? "on" : "off", t, m.rate, m.contacts,
                                 m.steps_per_rebuild);
        std::cout << fmt::format(
            "ember-bench dem state={} rolling={} threads={} particle_steps_per_s={:.6g}\n", state,
            rolling ? "on" : "off", t, m.rate);
      }
    }
  }
  std::cout << fmt::format("memory: {:.0f} bytes per particle (resident set growth)\n",
                           bytes_per_particle);
  return 0;
}

}  // namespace ember::app
