#include "coupling/coupled_solver.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <exception>

#include "core/error.hpp"
#include "core/same_bits.hpp"
#include "core/timer.hpp"

namespace ember::coupling {

CoupledSolver::CoupledSolver(const mesh::Mesh& mesh, dem::DemSolver& dem, const GasPhase& gas,
                             const CouplingSettings& settings)
    : mesh_(&mesh),
      dem_(&dem),
      gas_(gas),
      settings_(settings),
      dt_(dem.settings().time_step * settings.dem_steps),
      locator_(mesh, dem.settings().cell_size),
      void_fraction_(mesh, locator_, settings.void_fraction) {
  if (settings.dem_steps < 1) throw Error("coupling: dem_steps must be at least 1");
  if (settings.gas_at_particle == GasAtParticle::linear) {
    gradients_.emplace(mesh,
                       std::vector<char>(static_cast<std::size_t>(mesh.n_boundary_faces()), 0));
  }
  const cfd::FluidProperties fluid{gas.gas.density, gas.gas.viscosity};
  flow_ = std::make_unique<cfd::FlowSolver>(mesh, fluid, gas.flow_boundaries, gas.flow);
  turbulence_ = cfd::make_turbulence_model(gas.turbulence, mesh, fluid, gas.turbulence_boundaries,
                                           gas.turbulence_settings);
  turbulence_->initialise(gas.initial_turbulence.k, gas.initial_turbulence.epsilon);
  if (gas.energy) {
    const cfd::ThermalProperties thermal{gas.gas.heat_capacity, gas.gas.conductivity,
                                         gas.prandtl_turbulent};
    energy_ = std::make_unique<cfd::EnergySolver>(mesh, fluid, thermal, gas.thermal_boundaries,
                                                  gas.energy_settings);
    std::fill(energy_->temperature().begin(), energy_->temperature().end(),
              gas.initial_temperature);
  }
  uniform_temperature_.assign(static_cast<std::size_t>(mesh.n_cells()), gas.initial_temperature);
  for (auto& u : flow_->velocity()) u = Vec3{{gas.initial_velocity[0], gas.initial_velocity[1], 0}};
  compute_void_fraction();
  smooth_gas_temperature();
  flow_->void_fraction() = void_fraction_.void_fraction();
  flow_->initialise_flux();
  // The first momentum equation takes mu_eff = mu; the turbulence model sets it after it.
  feature_heat_.assign(dem.feature_heat_rate().size(), 0.0);
}

const std::vector<double>& CoupledSolver::gas_temperature() const {
  return energy_ ? energy_->temperature() : uniform_temperature_;
}

// The gas velocity the particles see: the cell's superficial velocity reconstructed from the
// face mass fluxes of the last gas step, u_s = (sum_f S_f S_f^T / |S_f|)^-1 sum_f S_f F_f /
// (rho |S_f|) (OpenFOAM's fvc::reconstruct), over the cell's void fraction. The cell-centre
// velocity of the collocated SIMPLEC is not used: at a jump of the drag coefficient (the
// surface of a bed) the Rhie-Chow flux smooths the pressure's kink, and the cell velocities
// next to it are off by tens of percent while the face fluxes keep continuity exactly.
void CoupledSolver::reconstruct_gas_velocity() {
  const mesh::Mesh& m = *mesh_;
  const auto nc = static_cast<std::size_t>(m.n_cells());
  const int ni = m.n_internal_faces();
  const auto& flux = flow_->mass_flux();
  const auto& alpha = flow_->void_fraction();  // the one the fluxes were computed with
  if (reconstruction_.size() != nc) {
    // (sum_f S_f S_f^T / |S_f|)^-1 per cell, a property of the mesh: xx, xy, yy.
    std::vector<std::array<double, 3>> tensor(nc, {0.0, 0.0, 0.0});
    for (int f = 0; f < m.n_faces(); ++f) {
      const Vec3& s = m.face_area_vectors[f];
      const double area = m.face_areas[f];
      const std::array<double, 3> t{s[0] * s[0] / area, s[0] * s[1] / area, s[1] * s[1] / area};
      for (int side = 0; side < (f < ni ? 2 : 1); ++side) {
        const auto c = static_cast<std::size_t>(side == 0 ? m.owner[f] : m.neighbour[f]);
        for (int k = 0; k < 3; ++k) tensor[c][k] += t[k];
      }
    }
    reconstruction_.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& t = tensor[c];
      const double det = t[0] * t[2] - t[1] * t[1];
      reconstruction_[c] = {t[2] / det, -t[1] / det, t[0] / det};
    }
  }
  gas_velocity_.assign(nc, Vec2{});
  const double rho = gas_.gas.density;
  for (int f = 0; f < m.n_faces(); ++f) {
    // Owner and neighbour alike: the neighbour's outward S and F both change sign.
    const Vec3& s = m.face_area_vectors[f];
    const double w = flux[f] / (rho * m.face_areas[f]);
    const Vec2 r{{s[0] * w, s[1] * w}};
    gas_velocity_[static_cast<std::size_t>(m.owner[f])] += r;
    if (f < ni) gas_velocity_[static_cast<std::size_t>(m.neighbour[f])] += r;
  }
  for (std::size_t c = 0; c < nc; ++c) {
    const auto& inv = reconstruction_[c];
    const Vec2 r = gas_velocity_[c];
    gas_velocity_[c] =
        (1.0 / alpha[c]) * Vec2{{inv[0] * r[0] + inv[1] * r[1], inv[1] * r[0] + inv[2] * r[1]}};
  }
}

const std::vector<double>& CoupledSolver::exchange_gas_temperature() const {
  // With smoothing the particles see the gas temperature smoothed (smooth_gas_temperature).
  return void_fraction_.smoothing() && energy_ ? smoothed_temperature_ : gas_temperature();
}

ExchangeInputs CoupledSolver::prepare_exchange() {
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  reconstruct_gas_velocity();
  const auto& u = flow_->velocity();
  cell_velocity_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) cell_velocity_[c] = {{u[c][0], u[c][1]}};
  const std::vector<double>& t_gas = exchange_gas_temperature();
  if (gradients_) {
    slopes_.fit(*mesh_, *gradients_, gas_velocity_, void_fraction_.void_fraction(), t_gas);
  }
  return {mesh_,
          &void_fraction_.shares(),
          settings_.models,
          gas_.gas,
          settings_.gravity,
          settings_.void_fraction.depth,
          &gas_velocity_,
          &t_gas,
          &void_fraction_.void_fraction(),
          &cell_velocity_,
          gradients_ ? &slopes_ : nullptr};
}

void CoupledSolver::finish_exchange(const ExchangeInputs& in) {
  dem::ParticleStore2& p = dem_->particles();
  exchange_share_out(in, p, sources_);
  if (!energy_) {
    std::fill(p.external_heat_rate.begin(), p.external_heat_rate.end(), 0.0);
    std::fill(sources_.heat.begin(), sources_.heat.end(), 0.0);
    std::fill(sources_.heat_conductance.begin(), sources_.heat_conductance.end(), 0.0);
  }
  // The particles' totals now, in a fixed order (deterministic): the DEM re-sorts them while
  // the gas side is finished (finish_gas_sources).
  balance_ = {};
  for (std::size_t i = 0; i < p.size(); ++i) {
    balance_.force_on_particles[0] += p.external_force[0][i];
    balance_.force_on_particles[1] += p.external_force[1][i];
    balance_.heat_to_particles += p.external_heat_rate[i];
  }
}

void CoupledSolver::exchange_with_particles() {
  const ExchangeInputs in = prepare_exchange();
  dem::ParticleStore2& p = dem_->particles();
  exchange_begin(in, p, sources_);
  // Each particle's loads in parallel (exchange.hpp); the share-out in particle order after.
  exchange_all_particles(in, p, sources_);
  finish_exchange(in);
  // The gas step takes the void fraction of this exchange; step 1 of the next one overwrites
  // void_fraction_ beside it.
  flow_->void_fraction() = void_fraction_.void_fraction();
}

namespace {
constexpr std::size_t kExchangeBlock = 1024;  // particles per block of the exchange ahead

// The x and y of each of `u` are `planar`'s, bit for bit (the exchange reads no z).
bool same_planar_bits(const std::vector<Vec3>& u, const std::vector<Vec2>& planar) {
  if (u.size() != planar.size()) return false;
  for (std::size_t c = 0; c < u.size(); ++c) {
    if (!same_bits(u[c][0], planar[c][0]) || !same_bits(u[c][1], planar[c][1])) return false;
  }
  return true;
}
}  // namespace

void CoupledSolver::swap_exchange_results() {
  dem::ParticleStore2& p = dem_->particles();
  std::swap(gas_velocity_, ahead_.gas_velocity);
  std::swap(cell_velocity_, ahead_.cell_velocity);
  std::swap(sources_, ahead_.sources);
  std::swap(balance_, ahead_.balance);
  for (int k = 0; k < 2; ++k) p.external_force[k].swap(ahead_.force[k]);
  p.external_heat_rate.swap(ahead_.heat);
}

void CoupledSolver::begin_exchange_ahead() {
  dem::ParticleStore2& p = dem_->particles();
  ahead_.valid = false;
  swap_exchange_results();  // the live names now hold the ahead's storage
  try {
    for (int k = 0; k < 2; ++k) p.external_force[k].resize(p.size());
    p.external_heat_rate.resize(p.size());
    ahead_.inputs = prepare_exchange();
    exchange_begin(ahead_.inputs, p, sources_);
  } catch (...) {
    swap_exchange_results();  // the step's own results back, as they were
    throw;
  }
  // What it reads, to tell at the next step whether it is still the exchange of that state.
  for (int k = 0; k < 2; ++k) ahead_.particle_velocity[k] = p.v[k];
  ahead_.particle_temperature = p.temperature;
  ahead_.particle_radius = p.radius;
  ahead_.flow_mass_flux = flow_->mass_flux();
  ahead_.flow_void_fraction = flow_->void_fraction();
  ahead_.gas_temperature = exchange_gas_temperature();
  ahead_.blocks = (p.size() + kExchangeBlock - 1) / kExchangeBlock;
  ahead_.queue->start(ahead_.blocks);
}

void CoupledSolver::exchange_ahead_work() {
  dem::ParticleStore2& p = dem_->particles();
  ahead_.queue->take([&](std::size_t b) {
    exchange_particles(ahead_.inputs, b * kExchangeBlock,
                       std::min(p.size(), (b + 1) * kExchangeBlock), p, sources_);
  });
}

void CoupledSolver::finish_exchange_ahead() {
  try {
    ahead_.queue->wait();
  } catch (...) {
    swap_exchange_results();
    throw;
  }
  // On this thread alone, momentum and heat in one pass (handing the heat part to the gas's
  // thread, when it is done first, made the step no quicker: docs/results.md, "Cost").
  finish_exchange(ahead_.inputs);
  swap_exchange_results();  // the step's own results back under the live names
  ahead_.valid = true;
}

bool CoupledSolver::exchange_ahead_is_current() const {
  if (!ahead_.valid || !void_fraction_is_current()) return false;
  const dem::ParticleStore2& p = dem_->particles();
  return same_bits(p.v[0], ahead_.particle_velocity[0]) &&
         same_bits(p.v[1], ahead_.particle_velocity[1]) &&
         same_bits(p.temperature, ahead_.particle_temperature) &&
         same_bits(p.radius, ahead_.particle_radius) &&
         same_planar_bits(flow_->velocity(), ahead_.cell_velocity) &&  // prepare_exchange's
         same_bits(flow_->mass_flux(), ahead_.flow_mass_flux) &&
         same_bits(flow_->void_fraction(), ahead_.flow_void_fraction) &&
         same_bits(exchange_gas_temperature(), ahead_.gas_temperature);
}

void CoupledSolver::take_exchange_ahead() {
  swap_exchange_results();
  ahead_.valid = false;
  flow_->void_fraction() = void_fraction_.void_fraction();  // as exchange_with_particles
}

// With smoothing the particles see the gas temperature smoothed with the same kernel, the one
// their heat is spread with (smooth_sources): then the heat balances exactly and no cell is
// driven past its particles' temperatures. Done whenever the gas temperature changes (after
// the energy equation, on the thread that solved it), so that the exchange between the steps
// need not.
void CoupledSolver::smooth_gas_temperature() {
  const CellSmoothing* smoothing = void_fraction_.smoothing();
  if (!smoothing || !energy_) return;
  // T~ = T_ref + (T - T_ref)~ with T_ref the mean gas temperature: a uniform gas stays exactly
  // uniform, and the differences keep their digits (smooth_sources).
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  const std::vector<double>& t = gas_temperature();
  smoothing_reference_temperature_ = 0;
  for (std::size_t c = 0; c < nc; ++c) smoothing_reference_temperature_ += t[c];
  smoothing_reference_temperature_ /= static_cast<double>(nc);
  smoothed_temperature_.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    smoothed_temperature_[c] = t[c] - smoothing_reference_temperature_;
  }
  smoothing->smooth(smoothed_temperature_, smoothing_work_);
  for (double& v : smoothed_temperature_) v += smoothing_reference_temperature_;
}

void CoupledSolver::finish_gas_sources(bool smoothed) {
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  const CellSmoothing* smoothing = void_fraction_.smoothing();
  if (smoothing && !smoothed) smooth_sources(*smoothing, false);
  // The heat reaches the gas explicitly, at T^n (so the first law holds to round-off): stable
  // while a cell's gas takes longer than a step to reach its particles' temperature,
  // K dt / (alpha rho_f c_f) < 1 with K = sum w h A / V.
  heat_exchange_number_ = 0;
  if (energy_) {
    const std::vector<double>& alpha = flow_->void_fraction();
    const double capacity = gas_.gas.density * gas_.gas.heat_capacity;
    std::size_t worst = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      const double number = sources_.heat_conductance[c] * dt_ / (alpha[c] * capacity);
      if (number > heat_exchange_number_) {
        heat_exchange_number_ = number;
        worst = c;
      }
    }
    if (heat_exchange_number_ > 1.0) {
      throw RunError(fmt::format(
          "coupling: the gas-particle heat exchange number K dt / (alpha rho_f c_f) is {:.3g} in "
          "cell {} (at most 1: the explicit exchange would drive the gas past its particles' "
          "temperature); take a smaller gas step (fewer coupling.dem_steps) or smooth the "
          "exchange over more cells (coupling.smoothing_width)",
          heat_exchange_number_, worst));
    }
  }
  // The gas's totals, in a fixed order (deterministic).
  const double depth = settings_.void_fraction.depth;
  for (std::size_t c = 0; c < nc; ++c) {
    const double volume = mesh_->cell_volumes[c] * depth;
    balance_.force_on_gas += volume * (sources_.momentum_explicit[c] -
                                       sources_.momentum_implicit[c] * cell_velocity_[c]);
    balance_.heat_to_gas += volume * sources_.heat[c];
  }
  load_gas_sources();
}

// The reactions spread with the solids fraction's kernel (Sun & Xiao 2015): the net force at
// u^n, S_explicit - beta u^n, is smoothed (its sum over the cells is kept to round-off); beta
// stays where the particles are, as the implicit part of the linearisation about u^n, so the
// force on the gas at u^n is the smoothed one. The heat is spread as each particle's exchange
// with the kernel's cells: its h A and its h A T_p (both positive) are smoothed, and each cell
// exchanges at its own temperature, Q = (h A T_p)~ - (h A)~ T. The smoothing's operator M is
// symmetric, so sum_c V (h A)~ T^n = sum_c V (h A) T~^n: at T^n the gas gets exactly minus the
// heat the particles get from the smoothed temperature T~ they see.
void CoupledSolver::smooth_sources(const CellSmoothing& smoothing, bool two_threads) {
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  for (auto& s : net_force_) s.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    for (int k = 0; k < 2; ++k) {
      net_force_[k][c] =
          sources_.momentum_explicit[c][k] - sources_.momentum_implicit[c] * cell_velocity_[c][k];
    }
  }
  if (energy_) {
    // h A (T_p - T_ref) per volume, from the net at T~ (the temperature the particles saw):
    // Q + K (T~ - T_ref). Temperatures are taken from T_ref, the mean gas temperature, so that
    // the net, a difference of the two smoothed parts, keeps its digits where the gas and the
    // particles are at nearly one temperature.
    const std::vector<double>& t_seen = smoothed_temperature_;
    const double t_ref = smoothing_reference_temperature_;
    for (std::size_t c = 0; c < nc; ++c) {
      sources_.heat[c] += sources_.heat_conductance[c] * (t_seen[c] - t_ref);
    }
    const std::array<std::span<double>, 4> fields{net_force_[0], net_force_[1], sources_.heat,
                                                  sources_.heat_conductance};
    if (two_threads) {
      // The force on one thread, the heat on the other (each field's solve is the same alone
      // or beside others, smoothing.hpp); neither throws, the fields being the cells' length.
#pragma omp parallel sections num_threads(2)
      {
#pragma omp section
        smoothing.smooth(std::span(fields).first(2), smoothing_work_);
#pragma omp section
        smoothing.smooth(std::span(fields).last(2), heat_smoothing_work_);
      }
    } else {
      smoothing.smooth(fields, smoothing_work_);
    }
    const std::vector<double>& t = gas_temperature();
    for (std::size_t c = 0; c < nc; ++c) {
      sources_.heat[c] -= sources_.heat_conductance[c] * (t[c] - t_ref);
    }
  } else {
    const std::array<std::span<double>, 2> fields{net_force_[0], net_force_[1]};
    smoothing.smooth(fields, smoothing_work_);
  }
  for (std::size_t c = 0; c < nc; ++c) {
    for (int k = 0; k < 2; ++k) {
      sources_.momentum_explicit[c][k] =
          net_force_[k][c] + sources_.momentum_implicit[c] * cell_velocity_[c][k];
    }
  }
}

void CoupledSolver::load_gas_sources() {
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  const std::vector<double>& alpha = flow_->void_fraction();
  auto& s_explicit = flow_->momentum_source();
  auto& s_implicit = flow_->momentum_source_coefficient();
  const double rho = gas_.gas.density;
  for (std::size_t c = 0; c < nc; ++c) {
    const Vec2 weight = gas_.gravity ? (alpha[c] * rho) * settings_.gravity : Vec2{};
    const Vec2 s = sources_.momentum_explicit[c] + weight;
    s_explicit[c] = Vec3{{s[0], s[1], 0.0}};
    s_implicit[c] = sources_.momentum_implicit[c];
  }
  if (energy_) energy_->heat_source() = sources_.heat;
}

void CoupledSolver::advance_flow() {
  flow_->begin_time_step();
  turbulence_->begin_time_step();
  if (energy_) {
    energy_->begin_time_step();
    // Eq. 23's diffusivity from the turbulence of the step's start, as the momentum equation
    // takes its mu_eff: the energy equation then needs nothing of this step's k-epsilon, and
    // the two may be solved side by side (step()).
    energy_->take_diffusivity(*flow_, turbulence_.get());
  }
  for (int i = 0; i < gas_.outer_iterations; ++i) {
    flow_->iterate(dt_);
    if (i + 1 < gas_.outer_iterations) turbulence_->correct(*flow_, dt_);
  }
}

void CoupledSolver::advance_turbulence() { turbulence_->correct(*flow_, dt_); }

void CoupledSolver::advance_energy() {
  if (energy_) energy_->transport(*flow_, dt_);
  smooth_gas_temperature();
}

int CoupledSolver::advance_particles(int done, const std::atomic<bool>* stop) {
  if (done == 0) std::fill(feature_heat_.begin(), feature_heat_.end(), 0.0);
  int s = done;
  for (; s < settings_.dem_steps; ++s) {
    // Stopped before a step, or between two parts of one: the rest goes on after.
    if (stop != nullptr && stop->load(std::memory_order_acquire)) return s;
    if (!dem_->step(stop)) return s;
    const std::vector<double>& q = dem_->feature_heat_rate();
    for (std::size_t f = 0; f < q.size(); ++f) feature_heat_[f] += q[f];
  }
  for (double& q : feature_heat_) q /= settings_.dem_steps;
  return s;
}

void CoupledSolver::compute_void_fraction() {
  const dem::ParticleStore2& p = dem_->particles();
  void_fraction_.compute(p);
  located_x_ = p.x[0];
  located_y_ = p.x[1];
}

bool CoupledSolver::void_fraction_is_current() const {
  const dem::ParticleStore2& p = dem_->particles();
  return located_x_ == p.x[0] && located_y_ == p.x[1];
}

namespace {
// Sets a flag, and a stage to its last value (2), when it goes out of scope, by a return or an
// exception, and wakes a thread that waits on the stage.
struct SetOnExit {
  SetOnExit(std::atomic<bool>& f, std::atomic<int>& s) : flag(f), stage(s) {}
  SetOnExit(const SetOnExit&) = delete;
  SetOnExit& operator=(const SetOnExit&) = delete;
  ~SetOnExit() {
    flag.store(true, std::memory_order_release);
    stage.store(2, std::memory_order_release);
    stage.notify_all();
  }
  std::atomic<bool>& flag;
  std::atomic<int>& stage;
};
}  // namespace

void CoupledSolver::step() {
  const Stopwatch step_clock;
  Stopwatch clock;
  // Steps 1 and 2 are done at the end of the previous step, beside the gas (below); again here
  // only if what they read has changed since (a first step, a resumed one, particles placed by
  // the caller).
  const bool exchange_ahead = exchange_ahead_is_current();
  if (!void_fraction_is_current()) compute_void_fraction();
  seconds_.locate_and_void_fraction += clock.seconds();
  clock.restart();
  if (exchange_ahead) {
    take_exchange_ahead();
    ++seconds_.exchanges_ahead;
  } else {
    ahead_.valid = false;
    exchange_with_particles();
  }
  seconds_.exchange += clock.seconds();
  clock.restart();
  const int threads = omp_get_max_threads();
  // With two threads the exchange's sources are smoothed here on both, not on the gas's alone
  // beside the DEM (finish_gas_sources): the gas's part is the longer one.
  const bool smoothed_here = threads >= 2 && energy_ && void_fraction_.smoothing();
  if (smoothed_here) {
    smooth_sources(*void_fraction_.smoothing(), true);
    seconds_.gas_sources += clock.seconds();
    clock.restart();
  }
  if (threads < 2) {
    Stopwatch part_clock;
    advance_particles(0, nullptr);
    seconds_.dem += part_clock.seconds();
    part_clock.restart();
    compute_void_fraction();
    seconds_.locate_and_void_fraction += part_clock.seconds();
    part_clock.restart();
    finish_gas_sources(false);
    seconds_.gas_sources += part_clock.seconds();
    part_clock.restart();
    advance_flow();
    advance_turbulence();
    advance_energy();
    seconds_.gas += part_clock.seconds();
  } else {
    // Steps 3 and 4 side by side: the gas on one thread, the DEM on the others (a nested team
    // when there are more than two). The DEM has its loads from the gas (exchange_with_particles)
    // and the gas its void fraction and the cell sources, which it smooths and loads before its
    // step (finish_gas_sources): the two share nothing. When the DEM's sub-steps are done
    // first, step 1 of the next gas step (the particles' new positions) follows on the DEM's
    // threads, and then the gas's energy equation, if the gas has come to it and its thread is
    // still on the k-epsilon (the two are independent: advance_flow); the gas's thread takes
    // blocks of step 1 when its step is done. When the gas is done first, the DEM stops at the
    // end of its sub-step and the rest of the sub-steps and step 1 run after, on all the
    // threads. The DEM sums in a fixed order whatever the team, step 1 joins its blocks in order
    // whoever did them, and the energy equation runs on one thread wherever it runs, so where
    // the hand-overs fall does not change a bit.
    // An exception may not leave a parallel region: it is carried out and rethrown.
    std::exception_ptr dem_failure, gas_failure, energy_failure;
    std::atomic<bool> gas_done{false}, void_fraction_open{false}, energy_taken{false};
    std::atomic<bool> exchange_open{false};  // the next step's exchange under way, ahead
    // The gas's progress, for the DEM's thread to wait on: 0 before its energy equation may
    // start, 1 after, 2 when the gas's part is over (however it ended).
    std::atomic<int> gas_stage{0};
    int dem_steps_done = 0;
    bool void_fraction_done = false;
    double dem_seconds = 0, void_fraction_seconds = 0, sources_seconds = 0, gas_seconds = 0;
    double energy_seconds = 0, ahead_seconds = 0;
    bool energy_beside = false;  // done on the DEM's thread, beside the k-epsilon
    const int levels = omp_get_max_active_levels();
    omp_set_max_active_levels(threads > 2 ? 2 : 1);
    // One part on a team of `team` threads, its exception kept.
    const auto run = [](int team, const auto& part, std::exception_ptr& failure) {
      omp_set_num_threads(team);
      try {
        part();
      } catch (...) {
        failure = std::current_exception();
      }
    };
    // The energy equation, on whichever thread claims it first.
    const auto energy_if_untaken = [&] {
      if (energy_taken.exchange(true, std::memory_order_acq_rel)) return false;
      run(
          1,
          [&] {
            const Stopwatch energy_clock;
            advance_energy();
            energy_seconds = energy_clock.seconds();
          },
          energy_failure);
      return true;
    };
#pragma omp parallel sections num_threads(2)
    {
#pragma omp section
      run(
          threads - 1,
          [&] {
            Stopwatch part_clock;
            dem_steps_done = advance_particles(0, &gas_done);
            dem_seconds = part_clock.seconds();
            if (dem_steps_done == settings_.dem_steps && !gas_done.load()) {
              part_clock.restart();
              const dem::ParticleStore2& p = dem_->particles();
              void_fraction_.begin(p);
              void_fraction_open.store(true, std::memory_order_release);
#pragma omp parallel
              void_fraction_.share_work();
              void_fraction_.finish();
              located_x_ = p.x[0];
              located_y_ = p.x[1];
              void_fraction_seconds = part_clock.seconds();
              void_fraction_done = true;
            }
            // Done before the gas (Cases 1-4: the gas is the longer part): take its energy
            // equation when it comes to it, and sleep until the gas is done rather than spin at
            // the end of the sections (libgomp spins some 300,000 turns by default), which on a
            // shared machine takes from the gas's core (Case 4's step -1.5%, docs/results.md,
            // "Cost").
            gas_stage.wait(0, std::memory_order_acquire);
            if (gas_stage.load(std::memory_order_acquire) == 1) energy_beside = energy_if_untaken();
            // The gas's thread still on its k-epsilon: the next step's exchange now, which
            // reads the particles' new state, the flow and the gas temperature, not the
            // k-epsilon (begin_exchange_ahead); the gas's thread takes blocks of it when done.
            if (energy_beside && void_fraction_done &&
                gas_stage.load(std::memory_order_acquire) == 1) {
              const Stopwatch ahead_clock;
              begin_exchange_ahead();
              exchange_open.store(true, std::memory_order_release);
#pragma omp parallel
              exchange_ahead_work();
              finish_exchange_ahead();
              ahead_seconds = ahead_clock.seconds();
            }
            for (int stage = gas_stage.load(std::memory_order_acquire); stage != 2;
                 stage = gas_stage.load(std::memory_order_acquire)) {
              gas_stage.wait(stage, std::memory_order_acquire);
            }
          },
          dem_failure);
#pragma omp section
      run(
          1,
          [&] {
            {
              // The DEM stops waiting for the gas however the gas's part ends.
              const SetOnExit done{gas_done, gas_stage};
              Stopwatch gas_clock;
              finish_gas_sources(smoothed_here);
              sources_seconds = gas_clock.seconds();
              gas_clock.restart();
              advance_flow();
              gas_stage.store(1, std::memory_order_release);
              gas_stage.notify_all();
              advance_turbulence();
              gas_seconds = gas_clock.seconds();
              energy_if_untaken();
            }
            // The DEM's sub-steps were done first and step 1 is under way: take blocks of it,
            // and of the next step's exchange when that is under way too.
            if (void_fraction_open.load(std::memory_order_acquire)) void_fraction_.share_work();
            if (exchange_open.load(std::memory_order_acquire)) exchange_ahead_work();
          },
          gas_failure);
    }
    omp_set_max_active_levels(levels);
    if (dem_failure) std::rethrow_exception(dem_failure);
    if (gas_failure) std::rethrow_exception(gas_failure);
    if (energy_failure) std::rethrow_exception(energy_failure);
    Stopwatch part_clock;
    if (dem_steps_done < settings_.dem_steps) advance_particles(dem_steps_done, nullptr);
    dem_seconds += part_clock.seconds();
    part_clock.restart();
    if (!void_fraction_done) compute_void_fraction();
    void_fraction_seconds += part_clock.seconds();
    seconds_.dem += dem_seconds;
    seconds_.locate_and_void_fraction += void_fraction_seconds;
    seconds_.gas_sources += sources_seconds;
    seconds_.exchange += ahead_seconds;
    seconds_.gas += gas_seconds + energy_seconds;
    if (energy_beside) seconds_.energy_beside_turbulence += energy_seconds;
  }
  seconds_.dem_and_gas += clock.seconds();
  seconds_.step += step_clock.seconds();
}

std::vector<double> CoupledSolver::wall_heat_flux() const {
  if (!energy_)
    return std::vector<double>(static_cast<std::size_t>(mesh_->n_boundary_faces()), 0.0);
  return energy_->wall_heat_flux();
}

GasState CoupledSolver::gas_state() const {
  GasState s;
  const auto& u = flow_->velocity();
  s.ux.resize(u.size());
  s.uy.resize(u.size());
  for (std::size_t c = 0; c < u.size(); ++c) {
    s.ux[c] = u[c][0];
    s.uy[c] = u[c][1];
  }
  s.p = flow_->pressure();
  s.alpha = flow_->void_fraction();
  s.flux = flow_->mass_flux();
  s.mu_eff = flow_->effective_viscosity();
  s.k = turbulence_->k();
  s.epsilon = turbulence_->epsilon();
  s.temperature = gas_temperature();
  return s;
}

void CoupledSolver::restore_gas_state(const GasState& s) {
  ahead_.valid = false;
  const auto nc = static_cast<std::size_t>(mesh_->n_cells());
  const auto nf = static_cast<std::size_t>(mesh_->n_faces());
  const auto check = [](const std::vector<double>& v, std::size_t n, const char* what) {
    if (v.size() != n) {
      throw InputError(
          fmt::format("gas state: '{}' has {} values, the mesh needs {}", what, v.size(), n));
    }
  };
  check(s.ux, nc, "ux");
  check(s.uy, nc, "uy");
  check(s.p, nc, "p");
  check(s.alpha, nc, "alpha");
  check(s.flux, nf, "flux");
  check(s.mu_eff, nf, "mu_eff");
  check(s.temperature, nc, "temperature");
  auto& u = flow_->velocity();
  for (std::size_t c = 0; c < nc; ++c) u[c] = Vec3{{s.ux[c], s.uy[c], 0.0}};
  flow_->pressure() = s.p;
  flow_->void_fraction() = s.alpha;
  flow_->restore_flux(s.flux);
  flow_->effective_viscosity() = s.mu_eff;
  if (!turbulence_->k().empty()) {
    check(s.k, nc, "k");
    check(s.epsilon, nc, "epsilon");
    turbulence_->restore(s.k, s.epsilon);
    // restore() recomputes mu_t only; mu_eff on the faces is the saved one.
    flow_->effective_viscosity() = s.mu_eff;
  }
  if (energy_) energy_->temperature() = s.temperature;
  smooth_gas_temperature();
}

}  // namespace ember::coupling
