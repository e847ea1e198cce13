#include "app/case_setup.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>

#include "cfd/convection_scheme.hpp"
#include "cfd/linear_solver.hpp"
#include "core/error.hpp"
#include "coupling/models.hpp"
#include "coupling/tube_bins.hpp"
#include "dem/walls_from_mesh.hpp"
#include "io/contact_history.hpp"
#include "io/restart.hpp"
#include "mesh/gmsh_reader.hpp"

namespace ember::app {
namespace {

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The registry row `name`, or InputError naming the key and the valid names.
void check_name(const std::string& where, const std::string& key, const std::string& name,
                const std::vector<std::string>& valid) {
  if (std::find(valid.begin(), valid.end(), name) == valid.end()) {
    throw InputError(
        fmt::format("{}: {}: unknown name '{}'; allowed: {}", where, key, name, joined(valid)));
  }
}

// The gas block as the coupled solver takes it; every mesh patch gets exactly one condition.
// The tube's patch must be a circle about tube.centre (the angles of Eqs. 34-35 are taken about
// it), and every bin must hold at least one face of it (a bin without faces has no h).
void check_tube_geometry(const mesh::Mesh& m, const config::TubeConfig& t, double depth,
                         const std::string& where) {
  const mesh::Patch& patch = m.patch(t.patch);
  double near = INFINITY, far = 0;
  for (int f = patch.start; f < patch.end(); ++f) {
    const Vec3& x = m.face_centres[static_cast<std::size_t>(f)];
    const double r = std::hypot(x[0] - t.centre[0], x[1] - t.centre[1]);
    near = std::min(near, r);
    far = std::max(far, r);
  }
  // A polygon of n faces inscribed in a circle has its face centres at the same radius; 5%
  // leaves room for a mesher's uneven faces.
  if (!(far <= 1.05 * near)) {
    throw InputError(fmt::format(
        "{}: tube.centre: [{:g}, {:g}] is not the centre of patch '{}': its faces lie {:.4g} to "
        "{:.4g} mm from it (a circle about the centre has them all at one distance); give the "
        "tube's centre as in the mesh",
        where, t.centre[0], t.centre[1], t.patch, 1e3 * near, 1e3 * far));
  }
  const coupling::TubeBins bins(m, t.patch, t.centre, depth, static_cast<int>(t.bins));
  std::string empty;
  int n_empty = 0;
  for (std::size_t b = 0; b < bins.area().size(); ++b) {
    if (bins.area()[b] > 0) continue;
    ++n_empty;
    if (n_empty <= 6) {
      empty += fmt::format("{}{:g}", empty.empty() ? "" : ", ",
                           (static_cast<double>(b) + 0.5) * 360.0 / static_cast<double>(t.bins));
    }
  }
  if (n_empty > 0) {
    throw InputError(fmt::format(
        "{}: tube.bins: {} bins of {:g} degrees, but {} of them (centred at {}{} degrees) hold no "
        "face of patch '{}', which has {} faces ({:.3g} degrees apart on average): use fewer "
        "bins, or a finer mesh on the tube",
        where, t.bins, 360.0 / static_cast<double>(t.bins), n_empty, empty,
        n_empty > 6 ? ", ..." : "", t.patch, patch.size, 360.0 / patch.size));
  }
}

void prepare_gas(CaseSetup& s, const std::string& where) {
  const auto& c = s.config;
  const config::GasConfig& g = *c.gas;
  check_name(where, "gas.turbulence", g.turbulence, cfd::turbulence_model_names());
  check_name(where, "gas.convection", g.convection, cfd::convection_scheme_names());
  check_name(where, "gas.energy_convection", g.energy_convection, cfd::convection_scheme_names());
  check_name(where, "gas.pressure_solver", g.pressure_solver, cfd::linear_solver_names());
  check_name(where, "gas.momentum_solver", g.momentum_solver, cfd::linear_solver_names());
  check_name(where, "gas.scalar_solver", g.scalar_solver, cfd::linear_solver_names());
  std::vector<std::string> drags, nusselts;
  for (const auto& m : coupling::drag_models) drags.emplace_back(m.name);
  for (const auto& m : coupling::nusselt_models) nusselts.emplace_back(m.name);
  check_name(where, "coupling.drag", c.coupling.drag, drags);
  check_name(where, "coupling.heat_transfer", c.coupling.heat_transfer, nusselts);

  coupling::GasPhase gas;
  gas.gas = {g.density, g.viscosity, g.conductivity, g.heat_capacity};
  gas.turbulence = g.turbulence;
  gas.outer_iterations = static_cast<int>(g.outer_iterations);
  gas.energy = g.energy;
  gas.gravity = g.gravity;
  gas.initial_velocity = g.initial_velocity;
  gas.initial_temperature = g.initial_temperature;
  gas.flow.convection = g.convection;
  gas.flow.velocity_relaxation = g.velocity_relaxation;
  gas.flow.momentum_solver = {g.momentum_solver, g.momentum_tolerance, 1000};
  gas.flow.pressure_solver = {g.pressure_solver, g.pressure_tolerance, 4000};
  gas.turbulence_settings.solver = {g.scalar_solver, g.momentum_tolerance, 1000};
  gas.turbulence_settings.relaxation = 1.0;  // transient: the time term bounds the update
  gas.energy_settings = {
      g.energy_convection, {g.scalar_solver, g.momentum_tolerance, 1000}, 1.0, "energy"};

  for (const std::string& patch : s.mesh.patch_names()) {
    const auto it = std::find_if(g.boundaries.begin(), g.boundaries.end(),
                                 [&](const auto& b) { return b.patch == patch; });
    if (it == g.boundaries.end()) {
      throw InputError(fmt::format(
          "{}: gas.boundaries: mesh patch '{}' has no gas condition; add an item with patch: {} "
          "and type: velocity_inlet, pressure_outlet, wall or slip",
          where, patch, patch));
    }
  }
  for (std::size_t i = 0; i < g.boundaries.size(); ++i) {
    const config::GasBoundaryConfig& b = g.boundaries[i];
    if (!s.mesh.has_patch(b.patch)) {
      throw InputError(
          fmt::format("{}: gas.boundaries[{}].patch: '{}' is not in mesh '{}'; its "
                      "patches are: {}",
                      where, i, b.patch, c.mesh.file.string(), joined(s.mesh.patch_names())));
    }
    const Vec3 u{{b.velocity[0], b.velocity[1], 0.0}};
    if (b.type == "velocity_inlet") {
      const double speed = norm(b.velocity);
      gas.flow_boundaries.push_back({b.patch, "velocity_inlet", u, 0.0, nullptr});
      gas.turbulence_boundaries.push_back({b.patch, "inlet", speed, b.intensity, b.length_scale});
      gas.thermal_boundaries.push_back(
          {b.patch, "inlet", b.temperature > 0 ? b.temperature : g.initial_temperature});
    } else if (b.type == "pressure_outlet") {
      gas.flow_boundaries.push_back({b.patch, "pressure_outlet", {}, b.pressure, nullptr});
      gas.turbulence_boundaries.push_back({b.patch, "outlet"});
      gas.thermal_boundaries.push_back({b.patch, "outlet", 0.0});
    } else if (b.type == "wall") {
      gas.flow_boundaries.push_back({b.patch, "no_slip_wall", {}, 0.0, nullptr});
      gas.turbulence_boundaries.push_back({b.patch, "wall"});
      gas.thermal_boundaries.push_back(
          {b.patch, b.temperature > 0 ? "fixed_temperature" : "adiabatic", b.temperature});
    } else {  // slip
      gas.flow_boundaries.push_back({b.patch, "slip", {}, 0.0, nullptr});
      gas.turbulence_boundaries.push_back({b.patch, "symmetry"});
      gas.thermal_boundaries.push_back({b.patch, "adiabatic", 0.0});
    }
  }
  // The gas starts with the inlet's turbulence everywhere.
  for (const auto& t : gas.turbulence_boundaries) {
    if (t.type == "inlet") {
      gas.initial_turbulence = cfd::inlet_turbulence(t.speed, t.intensity, t.length_scale);
    }
  }

  s.coupling.dem_steps = static_cast<int>(c.coupling.dem_steps);
  s.coupling.void_fraction = {c.particles.diameter, c.coupling.void_fraction_min,
                              static_cast<int>(c.coupling.sample_points),
                              c.coupling.smoothing_width};
  s.coupling.gas_at_particle = c.coupling.gas_at_particle == "linear"
                                   ? coupling::GasAtParticle::linear
                                   : coupling::GasAtParticle::cell_shares;
  s.coupling.models = {&coupling::drag_model(c.coupling.drag),
                       &coupling::nusselt_model(c.coupling.heat_transfer)};
  s.coupling.gravity = c.gravity;
  s.gas = std::move(gas);

  if (c.tube) {
    const config::TubeConfig& t = *c.tube;
    const auto gb = std::find_if(g.boundaries.begin(), g.boundaries.end(),
                                 [&](const auto& b) { return b.patch == t.patch; });
    if (gb == g.boundaries.end() || gb->type != "wall" || gb->temperature <= 0) {
      throw InputError(fmt::format(
          "{}: tube.patch: '{}' must be a gas wall at a fixed temperature (gas.boundaries item "
          "with patch: {}, type: wall, temperature: ...)",
          where, t.patch, t.patch));
    }
    const auto dw = std::find_if(c.walls.begin(), c.walls.end(),
                                 [&](const auto& w) { return w.patch == t.patch; });
    if (dw == c.walls.end() || dw->adiabatic || dw->temperature != gb->temperature) {
      throw InputError(fmt::format(
          "{}: tube.patch: '{}' must also be a DEM wall with thermal: fixed and the same "
          "temperature as its gas condition ({} K)",
          where, t.patch, gb->temperature));
    }
    s.tube_temperature = gb->temperature;
    check_tube_geometry(s.mesh, t, c.particles.diameter, where);
  }
}

}  // namespace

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

  if (c.gas) prepare_gas(s, where);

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
