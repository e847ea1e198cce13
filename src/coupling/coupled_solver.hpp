// The paper's coupled time loop (DESIGN.md, "Parts and the way data flows"). One gas step of
// dt_f = n dt_p takes the state at t^n to t^(n+1):
//   1. the void fraction of every cell from the particles at t^n (Eq. 20);
//   2. drag and buoyancy on every particle from the gas at t^n (Eqs. 24-29) and the
//      gas-particle convection (Eqs. 31-32), held over the DEM sub-steps, and their reactions
//      per cell (Eqs. 30, 33), so that momentum and heat balance to round-off (exchange.hpp);
//   3. n DEM steps (contacts and conduction, Eqs. 1-17);
//   4. the gas from t^n to t^(n+1) by implicit Euler: `outer_iterations` SIMPLEC iterations,
//      each followed by the turbulence model, then the energy equation (Eqs. 18-23), with the
//      void fraction of 1, the sources of 2 and, optionally, gravity alpha rho_f g in Eq. 19.
// Steps 3 and 4 share no data (the DEM takes the forces of 2, the gas the void fraction of 1
// and the sources of 2), so on two or more threads they run side by side, the gas on one
// thread and the DEM on the rest: the gas step gains little from a second thread (its pressure
// factorisation is serial), the DEM nearly doubles. Each part's results do not depend on its
// thread count, so the run is the same bit for bit either way. Step 1 of the next gas step
// needs only the particles' new positions, so it follows step 3 on the DEM's threads, while the
// gas (the longer part on the paper's meshes) still runs; the gas has taken its void fraction
// beforehand. After step() the void fraction is therefore that of the particles at t^(n+1);
// step() locates them again first if they were moved from outside. When the gas is done first
// the DEM's last sub-steps and step 1 run on all the threads. The gas's side of step 2 (its
// sources smoothed and loaded) runs on the gas's thread at the start of step 4: the DEM needs
// only the particles' loads. The energy equation takes its diffusivity from the turbulence of
// the step's start (as the momentum equation its mu_eff) and so is independent of the last
// k-epsilon correction: when the DEM's thread is free first it solves the energy equation
// beside the gas's k-epsilon, and then step 2 of the next gas step, which reads the particles'
// new state, the flow and the gas temperature but not the k-epsilon; the gas's thread takes
// blocks of it when its k-epsilon is done. The next step() takes that exchange up only if
// nothing it read has changed since, bit for bit (else it exchanges anew), and until then the
// solver shows the step's own exchange (its loads, sources and balance).
// The reaction of step 2 enters the gas semi-implicitly (explicit part plus beta u^(n+1)), so
// stiff drag in a dense bed stays stable at the paper's step.
// The gas velocity the particles see is the cell's superficial velocity reconstructed from the
// face mass fluxes, over its void fraction, not SIMPLEC's cell-centre velocity, which is off by
// tens of percent next to a jump of the drag (a bed's surface) while the fluxes are exact; the
// gas's implicit term acts on its own cell velocity, with the difference in the explicit part,
// so the two forces still balance to round-off (tests/verification/coupling: a packed bed's
// pressure drop is within 1% of the Di Felice value instead of 17% below it).
//
// Usage: CoupledSolver s(mesh, dem, gas, settings); while (...) s.step();
// Limitations: 2D (cell volume = area x d_p); particles take the gas state of the cell that
// holds their centre (no interpolation inside the cell); one particle diameter for d_p.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cfd/energy.hpp"
#include "cfd/simplec.hpp"
#include "cfd/turbulence.hpp"
#include "core/block_queue.hpp"
#include "coupling/cell_locator.hpp"
#include "coupling/exchange.hpp"
#include "coupling/void_fraction.hpp"
#include "dem/dem_solver.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

// The gas phase as the solvers of src/cfd take it.
struct GasPhase {
  GasProperties gas;
  double prandtl_turbulent = 0.85;
  std::string turbulence = "k_epsilon";  // registry name (cfd/turbulence.hpp)
  std::vector<cfd::FlowBoundarySpec> flow_boundaries;
  std::vector<cfd::TurbulenceBoundarySpec> turbulence_boundaries;
  std::vector<cfd::ThermalBoundarySpec> thermal_boundaries;
  cfd::FlowSettings flow;
  cfd::TurbulenceSettings turbulence_settings;
  cfd::ScalarTransportSettings energy_settings;
  int outer_iterations = 2;
  bool energy = true;   // solve Eq. 23 and exchange heat with the particles
  bool gravity = true;  // alpha rho_f g in Eq. 19
  Vec2 initial_velocity{};
  double initial_temperature = 273.0;
  cfd::InletTurbulence initial_turbulence{1e-4, 1e-4};
};

// How a particle sees the gas of the cells it overlaps (exchange.hpp): their cell values, or
// those carried linearly to the particle by the cells' gradients.
enum class GasAtParticle { cell_shares, linear };

struct CouplingSettings {
  int dem_steps = 10;  // DEM steps per gas step
  VoidFractionSettings void_fraction;
  ExchangeModels models;
  Vec2 gravity{};
  GasAtParticle gas_at_particle = GasAtParticle::cell_shares;
};

// Totals of the last exchange (step 2), for the balance checks.
struct ExchangeBalance {
  Vec2 force_on_particles{};  // sum of drag + buoyancy on the particles [N]
  Vec2 force_on_gas{};        // sum over cells of (S_explicit - beta u^n) V [N]
  double heat_to_particles = 0;
  double heat_to_gas = 0;  // sum over cells of Q_fp V [W]
};

// Wall time spent in each part of the steps so far [s].
// Steps 3 and 4 run side by side on two or more threads (CoupledSolver::step), and step 1 of
// the next gas step follows step 3 on the DEM's threads: then `dem`, `gas` and
// `locate_and_void_fraction` are each part's own time (the DEM's and step 1's including what
// runs on all the threads after the gas is done; `gas_sources` the gas's side of the exchange,
// on the gas's thread before its step), `dem_and_gas` the wall time of the pair
// (DEM and void fraction beside the gas), and `step` the wall time of the whole steps, less than
// the sum of the parts; on one thread the parts add up.
struct PhaseSeconds {
  double locate_and_void_fraction = 0;
  // step 2 up to the particles' loads, before the DEM and the gas (when done ahead, at the end
  // of the step before, its own time there beside the gas)
  double exchange = 0;
  double gas_sources = 0;  // step 2's gas side (finish_gas_sources), beside the DEM
  double dem = 0;
  double gas = 0;
  double dem_and_gas = 0;
  double step = 0;
  // Of `gas`: the energy equation's own time when the DEM's thread took it, beside the gas's
  // k-epsilon.
  double energy_beside_turbulence = 0;
  // Gas steps whose exchange (step 2) was done ahead, at the end of the step before, beside the
  // gas's k-epsilon (CoupledSolver::step), and taken up.
  std::int64_t exchanges_ahead = 0;
};

// The gas fields a checkpoint holds: with them a resumed run is bit-identical.
struct GasState {
  std::vector<double> ux, uy, p, alpha, flux, mu_eff, k, epsilon, temperature;
};

class CoupledSolver {
 public:
  // `dem` is stepped by this solver; it must outlive it.
  CoupledSolver(const mesh::Mesh& mesh, dem::DemSolver& dem, const GasPhase& gas,
                const CouplingSettings& settings);

  // One gas step (steps 1-4 above).
  void step();

  [[nodiscard]] double time_step() const { return dt_; }
  [[nodiscard]] double time() const { return dem_->time(); }
  [[nodiscard]] int dem_steps() const { return settings_.dem_steps; }
  [[nodiscard]] dem::DemSolver& dem() { return *dem_; }
  [[nodiscard]] const dem::DemSolver& dem() const { return *dem_; }
  [[nodiscard]] cfd::FlowSolver& flow() { return *flow_; }
  [[nodiscard]] const cfd::FlowSolver& flow() const { return *flow_; }
  [[nodiscard]] const cfd::TurbulenceModel& turbulence() const { return *turbulence_; }
  // Null when gas.energy is off.
  [[nodiscard]] const cfd::EnergySolver* energy() const { return energy_.get(); }
  // Gas temperature per cell (uniform gas.initial_temperature when energy is off).
  [[nodiscard]] const std::vector<double>& gas_temperature() const;
  [[nodiscard]] const VoidFraction& void_fraction() const { return void_fraction_; }
  [[nodiscard]] const CellLocator& locator() const { return locator_; }
  [[nodiscard]] const ExchangeSources& sources() const { return sources_; }
  [[nodiscard]] const ExchangeBalance& balance() const { return balance_; }
  // The largest K dt / (alpha rho_f c_f) of the last exchange (K: the cell's sum w h A / V):
  // the explicit heat exchange's step number, at most 1 (a RunError past it).
  [[nodiscard]] double heat_exchange_number() const { return heat_exchange_number_; }
  // The gas velocity per cell as the particles saw it in the last exchange (reconstructed from
  // the face fluxes, see above) [m/s].
  [[nodiscard]] const std::vector<Vec2>& particle_gas_velocity() const { return gas_velocity_; }
  [[nodiscard]] const PhaseSeconds& seconds() const { return seconds_; }
  [[nodiscard]] const GasPhase& gas_phase() const { return gas_; }
  [[nodiscard]] const CouplingSettings& settings() const { return settings_; }
  // Heat from each DEM wall feature into the particles, averaged over the DEM sub-steps of the
  // last gas step [W] (the particle-tube flux of Eq. 35 is built from it).
  [[nodiscard]] const std::vector<double>& feature_heat_rate() const { return feature_heat_; }
  // Heat flow into the gas through every boundary face over the last gas step [W per m depth]
  // (energy.hpp; zero when energy is off).
  [[nodiscard]] std::vector<double> wall_heat_flux() const;

  [[nodiscard]] GasState gas_state() const;
  // Sets the gas fields of a checkpoint (taken at the end of a gas step).
  void restore_gas_state(const GasState& s);

 private:
  void reconstruct_gas_velocity();
  // Step 2 up to the particles' loads and the cells' raw sources (and the particles' totals).
  void exchange_with_particles();
  // Step 2's parts: the gas as the particles see it now (the inputs of exchange.hpp), and after
  // the particles' loads the share-out to the cells and the particles' totals.
  [[nodiscard]] ExchangeInputs prepare_exchange();
  void finish_exchange(const ExchangeInputs& in);
  [[nodiscard]] const std::vector<double>& exchange_gas_temperature() const;
  // Step 2 of the next gas step done ahead, on the DEM's thread once it has solved the energy
  // equation while the gas's thread is still on the k-epsilon (which the exchange does not
  // read), the gas's thread taking blocks of particles when it is done: begin, work (either
  // thread), finish (the thread that began). Its results are kept apart (ahead_) until the next
  // step() takes them, so that between the steps the solver shows this step's exchange; the
  // next step() takes them only if nothing the exchange read has changed since, bit for bit
  // (else it exchanges anew), so the run is the same as without it.
  void begin_exchange_ahead();
  void exchange_ahead_work();
  void finish_exchange_ahead();
  [[nodiscard]] bool exchange_ahead_is_current() const;
  void take_exchange_ahead();
  void swap_exchange_results();  // the exchange's results and ahead_'s
  // The gas temperature the particles see, smoothed (when the void fraction is), after every
  // change of the gas temperature.
  void smooth_gas_temperature();
  // The gas's side of the exchange, beside the DEM: the cell sources smoothed, checked and
  // loaded into the gas solvers, ahead of step 4; `smoothed`: smooth_sources was done for
  // them already, at the step's start on both threads.
  void finish_gas_sources(bool smoothed);
  // With two_threads, the force and the heat side by side on a team of two.
  void smooth_sources(const CellSmoothing& smoothing, bool two_threads);
  // Step 3 from sub-step `done` on; once *stop is set it stops before a sub-step or between two
  // parts of one (DemSolver::step). Returns the sub-steps done (dem_steps when complete); an
  // unfinished one is finished by the next call.
  int advance_particles(int done, const std::atomic<bool>* stop);
  // Step 4 in three parts: the flow (all but the last k-epsilon correction, and the energy
  // equation's diffusivity, from the turbulence of the step's start), then the last k-epsilon
  // correction and the energy equation with the smoothed gas temperature, independent of each
  // other.
  void advance_flow();
  void advance_turbulence();
  void advance_energy();
  // The exchange's sources into the gas solvers (finish_gas_sources).
  void load_gas_sources();
  // Step 1, and the positions it is of (void_fraction_is_current()).
  void compute_void_fraction();
  [[nodiscard]] bool void_fraction_is_current() const;

  const mesh::Mesh* mesh_;
  dem::DemSolver* dem_;
  GasPhase gas_;
  CouplingSettings settings_;
  double dt_;
  CellLocator locator_;
  VoidFraction void_fraction_;
  std::unique_ptr<cfd::FlowSolver> flow_;
  std::unique_ptr<cfd::TurbulenceModel> turbulence_;
  std::unique_ptr<cfd::EnergySolver> energy_;
  std::vector<double> uniform_temperature_;
  ExchangeSources sources_;
  ExchangeBalance balance_;
  std::vector<Vec2> gas_velocity_;  // seen by the particles (reconstruct_gas_velocity)
  std::vector<std::array<double, 3>> reconstruction_;  // the inverse face tensor per cell
  std::vector<Vec2> cell_velocity_;                    // the gas's cell velocity at the exchange
  std::array<std::vector<double>, 2> net_force_;       // S_explicit - beta u^n, smoothed
  std::vector<double> smoothed_temperature_;    // the gas temperature the particles see, smoothed
  double smoothing_reference_temperature_ = 0;  // T_ref of smoothed_temperature_
  // The smoothing's work space for the gas temperature and the source fields (the solids
  // fraction's is the void fraction's own: the two may be smoothed at once).
  CellSmoothing::Work smoothing_work_;
  CellSmoothing::Work heat_smoothing_work_;  // the heat's, beside the force's (smooth_sources)
  double heat_exchange_number_ = 0;          // of the last exchange
  std::optional<cfd::LeastSquaresGradient> gradients_;  // for GasAtParticle::linear
  GasSlopes slopes_;
  std::vector<double> feature_heat_;
  std::vector<double> located_x_, located_y_;  // the particle centres void_fraction_ is of
  // The exchange done ahead (begin_exchange_ahead): its results, what it read, its blocks.
  struct ExchangeAhead {
    bool valid = false;
    ExchangeInputs inputs;
    std::vector<Vec2> gas_velocity, cell_velocity;
    ExchangeSources sources;
    ExchangeBalance balance;
    std::array<std::vector<double>, 2> force;
    std::vector<double> heat;
    std::array<std::vector<double>, 2> particle_velocity;
    std::vector<double> particle_temperature, particle_radius;
    std::vector<double> flow_mass_flux, flow_void_fraction, gas_temperature;
    std::size_t blocks = 0;
    // The blocks' hand-out, held by pointer so that the solver stays movable.
    std::unique_ptr<BlockQueue> queue = std::make_unique<BlockQueue>();
  };
  ExchangeAhead ahead_;
  PhaseSeconds seconds_;
};

}  // namespace ember::coupling
