#include "app/case_setup.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>

#include "core/error.hpp"
#include "dem/walls_from_mesh.hpp"
#include "io/contact_history.hpp"
#include "io/restart.hpp"
#include "mesh/gmsh_reader.hpp"

namespace ember::app {

CaseSetup prepare_case(const std::filesystem::path& case_file) {
  CaseSetup s;
  s.config = config::load_case(case_file);
  const auto& c = s.config;
  const std::string where = case_file.string();
  // Gmsh sets OpenMP's thread count to its own (1): keep the one asked for (--threads,
  // OMP_NUM_THREADS), or every run would go on one thread.
  const int threads = omp_get_max_threads();
  s.mesh = mesh::load_mesh(c.mesh.file, c.mesh.parameters);
  omp_set_num_threads(threads);

  std::vector<dem::WallProperties> walls;
  for (const auto& w : c.walls) {
    if (!s.mesh.has_patch(w.patch)) {
      std::string names;
      for (const auto& n : s.mesh.patch_names()) names += (names.empty() ? "" : ", ") + n;
      throw InputError(fmt::format("{}: walls: patch '{}' is not in mesh '{}'; its patches are: {}",
                                   where, w.patch, c.mesh.file.string(), names));
    }
    dem::WallProperties p;
    p.name = w.patch;
    p.adiabatic = w.adiabatic;
    p.temperature = w.temperature;
    p.oscillation_amplitude = w.oscillation_amplitude;
    p.oscillation_frequency = w.oscillation_frequency;
    walls.push_back(p);
  }
  s.walls = dem::walls_from_mesh(s.mesh, walls);
  s.domain = dem::domain_outline(s.mesh);

  s.contact.normal_stiffness = c.contact.normal_stiffness;
  s.contact.tangential_stiffness_ratio = c.contact.tangential_stiffness_ratio;
  s.contact.restitution = c.contact.restitution;
  s.contact.sliding_friction = c.contact.sliding_friction;
  s.contact.rolling_friction = c.contact.rolling_friction;
  s.contact.rolling_damping_ratio = c.contact.rolling_damping_ratio;
  try {
    (void)dem::make_contact_model(c.contact.model, s.contact);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: contact.model: {}", where, e.what()));
  }

  s.material.radius = 0.5 * c.particles.diameter;
  s.material.density = c.particles.density;
  s.material.heat_capacity = c.particles.heat_capacity;
  s.material.temperature = c.particles.initial_temperature;

  s.settings.time_step = c.dem.time_step;
  s.settings.skin = c.dem.skin;
  s.settings.cell_size = c.dem.cell_size;
  s.settings.gravity = c.gravity;
  s.settings.particle_conductivity = c.particles.conductivity;
  s.settings.wall_conductivity = c.contact.wall_conductivity;

  // Eq. 36 for the lightest particle of the case.
  double lightest = dem::sphere_mass(s.material.radius, s.material.density);
  if (!c.restart.read.empty()) {
    const io::RestartData r = io::read_restart(c.restart.read);
    if (r.particles.size() == 0) {
      throw InputError(
          fmt::format("{}: restart.read: '{}' holds no particles", where, c.restart.read.string()));
    }
    lightest = *std::min_element(r.particles.mass.begin(), r.particles.mass.end());
    const double d_max =
        2 * *std::max_element(r.particles.radius.begin(), r.particles.radius.end());
    if (c.dem.cell_size < d_max + c.dem.skin) {
      throw InputError(fmt::format(
          "{}: dem.cell_size: {} m is smaller than the largest diameter in '{}' plus the skin "
          "({} m)",
          where, c.dem.cell_size, c.restart.read.string(), d_max + c.dem.skin));
    }
  }
  const double dt_max = dem::largest_stable_time_step(lightest, c.contact.normal_stiffness);
  if (c.dem.time_step > dt_max) {
    throw InputError(fmt::format(
        "{}: dem.time_step: {:g} s exceeds a tenth of the contact oscillation period (Eq. 36, "
        "T_s = 2 pi sqrt(m/k_n) = {:.4g} s for m = {:.4g} kg, k_n = {:g} N/m); largest allowed "
        "step: {:.4g} s",
        where, c.dem.time_step, 10 * dt_max, lightest, c.contact.normal_stiffness, dt_max));
  }

  if (c.fill) {
    // The insertion region must overlap the domain.
    mesh::BoundingBox b = s.mesh.bounding_box();
    const auto& f = *c.fill;
    if (f.region_max[0] <= b.min[0] || f.region_min[0] >= b.max[0] || f.region_max[1] <= b.min[1] ||
        f.region_min[1] >= b.max[1]) {
      throw InputError(
          fmt::format("{}: fill.region: [{}, {}] x [{}, {}] m lies outside the mesh, which spans "
                      "[{}, {}] x [{}, {}] m",
                      where, f.region_min[0], f.region_max[0], f.region_min[1], f.region_max[1],
                      b.min[0], b.max[0], b.min[1], b.max[1]));
    }
  }
  return s;
}

InitialState initial_state(const CaseSetup& setup) {
  const auto& c = setup.config;
  InitialState state;
  if (!c.restart.read.empty()) {
    io::RestartData r = io::read_restart(c.restart.read);
    state.particles = std::move(r.particles);
    state.time = r.info.time;
    state.histories = io::resume_state_from(r.extras, state.particles, c.restart.read.string());
    return state;
  }
  const auto& f = *c.fill;
  dem::insert_random(state.particles, f.count, setup.material, {f.region_min, f.region_max},
                     setup.walls, setup.domain, f.seed);
  return state;
}

dem::DemSolver make_solver(const CaseSetup& setup, InitialState state) {
  return dem::DemSolver(setup.settings,
                        dem::make_contact_model(setup.config.contact.model, setup.contact),
                        setup.walls, std::move(state.particles), state.time,
                        state.histories ? &*state.histories : nullptr);
}

}  // namespace ember::app
