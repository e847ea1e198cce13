// The particle engine: soft-sphere DEM with contact heat conduction (Eqs. 1-17 of the paper).
//
// Time integration is velocity Verlet (half kick, drift, loads, half kick): explicit as in the
// paper, second order for the conservative part, one load evaluation per step, and the scheme
// LAMMPS uses, so the two can be compared step for step. Temperatures advance by explicit Euler
// (Eq. 13) with the heat rates of the same load evaluation.
//
// Neighbours: a linked-cell grid (the paper's DEM cells) gives a half Verlet list with a skin,
// rebuilt only when some particle (or a moving wall) has moved more than half the skin since the
// last build. At each rebuild the particles are re-sorted by cell so that neighbours sit close in
// memory; contact histories follow their pair by particle id.
//
// Determinism: the pair loop runs over fixed bands of cell rows, even bands in parallel and
// then odd ones, so every particle's loads are summed in an order that does not depend on the
// number of OpenMP threads: results are bit-identical on any thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "dem/contact/contact_model.hpp"
#include "dem/particle_store.hpp"
#include "dem/walls.hpp"

namespace ember::dem {

struct DemSettings {
  double time_step = 0;              // [s]
  double skin = 0;                   // Verlet skin [m]
  double cell_size = 0;              // DEM cell edge [m]; >= largest diameter + skin
  Vec2 gravity{};                    // [m/s2]
  double particle_conductivity = 0;  // k_pp of Eq. 15 [W/m/K]
  double wall_conductivity = 0;      // k_pw of Eq. 17 [W/m/K]
};

struct DemStatistics {
  std::int64_t rebuilds = 0;
  std::int64_t particle_contacts = 0;  // in the last step
  std::int64_t wall_contacts = 0;      // in the last step
  std::int64_t neighbour_pairs = 0;    // half-list entries at the last rebuild
};

// Eq. 36: the DEM step must be at most a tenth of the oscillation period T_s = 2 pi sqrt(m/k_n)
// of the lightest particle. Returns that largest allowed step.
double largest_stable_time_step(double lightest_mass, double normal_stiffness);

class DemSolver {
 public:
  struct ContactHistories;
  // A new run on `particles` (their loads are computed here), or, with `resume`, the
  // continuation of a saved one: the particles then carry the loads of their last step (force,
  // torque, heat rate) and `resume` the contact springs, and the run goes on as if never stopped.
  DemSolver(const DemSettings& settings, ContactModel law, WallSet walls, ParticleStore2 particles,
            double start_time = 0.0, const ContactHistories* resume = nullptr);

  // One DEM step of settings.time_step. With `stop`, the step goes in parts (the drift with any
  // rebuild; the pairs of each band of cell rows, even bands then odd; the walls and the second
  // half kick): when *stop is set after a part the call returns false with the step
  // unfinished, and the next call goes on from there (each call does at least one part).
  // CoupledSolver: the gas's thread, its own step done, waits for a part of a DEM step, not a whole
  // one, before the two threads share the rest. Returns whether the step is done.
  bool step(const std::atomic<bool>* stop = nullptr);
  void advance(std::int64_t steps) {
    for (std::int64_t s = 0; s < steps; ++s) step();
  }

  // A step begun with a stop and not yet finished (step()).
  [[nodiscard]] bool step_pending() const { return step_pending_; }
  [[nodiscard]] double time() const { return time_; }
  [[nodiscard]] std::int64_t step_count() const { return step_count_; }
  // A resumed run carries on the saved run's step count (checkpoint names, logs, summary).
  void set_step_count(std::int64_t steps) { step_count_ = steps; }
  [[nodiscard]] const ParticleStore2& particles() const { return p_; }
  // Writable access (external loads, held particles in tests). Moving or resizing particles
  // through it needs a call to particles_changed() before the next step.
  [[nodiscard]] ParticleStore2& particles() { return p_; }
  // The neighbour lists are rebuilt at the next step (after its drift). A run that saves its
  // state calls it, so that a run resumed from that state builds the same lists at the same
  // moment and stays bit-identical.
  void particles_changed();
  [[nodiscard]] const WallSet& walls() const { return walls_; }
  [[nodiscard]] const DemSettings& settings() const { return settings_; }
  [[nodiscard]] const DemStatistics& statistics() const { return stats_; }

  // Heat flow from wall w into the particles during the last step [W] (Eqs. 16-17, summed).
  [[nodiscard]] double wall_heat_rate(std::size_t w) const { return wall_heat_rate_[w]; }
  // The same per wall feature (segment or vertex; see WallSet), for binning around a tube.
  [[nodiscard]] const std::vector<double>& feature_heat_rate() const { return feature_heat_rate_; }

  // Contact histories (tangential spring, rolling angle) keyed by particle ids: particle pairs
  // with the smaller id first and the history in its frame, and (particle id, wall feature).
  struct ContactHistories {
    std::vector<std::int64_t> pair_first, pair_second;
    std::vector<double> pair_tx, pair_ty, pair_roll;
    std::vector<std::int64_t> wall_particle, wall_feature;
    std::vector<double> wall_tx, wall_ty, wall_roll;
  };
  [[nodiscard]] ContactHistories contact_histories() const;

  // Translational plus rotational kinetic energy of all particles [J].
  [[nodiscard]] double kinetic_energy() const;

  // Velocity changes of the integrator are applied to these particles only when the flag is 1
  // (tests hold particles in place). Empty: all move.
  std::vector<std::uint8_t> frozen;

 private:
  void rebuild();
  struct PairRecord;
  void collect_histories(std::vector<PairRecord>& pairs, std::vector<PairRecord>& walls) const;
  // The histories of the lists before the rebuild (old_lists_), found through the re-sort's
  // permutation: for the particles of the last rebuild, in the same order then.
  void carry_histories();
  // The same through the records keyed by particle ids (old_pairs_, old_walls_).
  void restore_histories_by_id();
  void sort_particles_by_cell();
  void build_neighbour_list();
  void build_wall_candidates();
  // step()'s first part: the half kick, the drift and any rebuild.
  void drift();
  // finish_step: also the second half kick and the temperature update of step(). From the
  // part load_part_ names; false if `stop` was set before a part (load_part_ then names it),
  // which is not looked at before the first part unless `progressed` (step() drifted first).
  bool compute_loads(bool finish_step = false, const std::atomic<bool>* stop = nullptr,
                     bool progressed = false);
  void restore_histories(const ContactHistories& h);
  template <typename Law>
  bool compute_loads_with(const Law& law, double dt, bool finish_step,
                          const std::atomic<bool>* stop, bool progressed);
  void update_walls(double t);

  DemSettings settings_;
  ContactModel law_;
  WallSet walls_;
  ParticleStore2 p_;
  double time_ = 0;
  std::int64_t step_count_ = 0;
  DemStatistics stats_;
  bool rebuild_needed_ = true;
  bool histories_pending_ = false;  // old_pairs_/old_walls_ hold histories to apply

  // Linked-cell grid.
  Vec2 grid_lo_{}, grid_hi_{};
  int nx_ = 0, ny_ = 0;
  std::vector<std::uint32_t> particle_cell_;
  std::vector<std::uint32_t>
      cell_start_;  // particles of cell c: [cell_start_[c], cell_start_[c+1])
  std::vector<std::uint32_t> wall_cell_offsets_, wall_cell_features_;  // features near each cell

  // Half neighbour list (CSR by particle) with the contact history per entry.
  std::vector<std::uint32_t> nbr_offsets_, nbr_partner_;
  std::vector<double> nbr_tx_, nbr_ty_, nbr_roll_;
  // First particle of each band of cell rows (the pair loop's unit of parallel work).
  std::vector<std::uint32_t> band_start_;

  // Wall candidates per particle (CSR), with history and heat per entry.
  std::vector<std::uint32_t> wall_offsets_, wall_feature_;
  std::vector<double> wall_tx_, wall_ty_, wall_roll_, wall_heat_;
  std::vector<std::uint32_t> wall_particles_;  // those with a wall candidate, in order

  // Positions and wall shifts at the last rebuild, for the skin criterion.
  std::vector<double> x_ref_[2];
  std::vector<Vec2> wall_shift_ref_;
  std::vector<Vec2> wall_shift_, wall_velocity_;
  double max_wall_reach_ = 0;

  std::vector<double> wall_heat_rate_, feature_heat_rate_;

  // The particle data the pair loop reads of a partner, one cache line per particle.
  struct alignas(64) PackedParticle {
    double x, y, vx, vy, omega, radius, mass, temperature;
  };
  std::vector<PackedParticle> packed_;
  bool packed_current_ = false;  // packed_ and a zeroed load_ made by step() for this step
  // Where an unfinished step stands (step() with a stop): its loads' next part.
  enum class LoadPart { pack, even_bands, odd_bands, walls };
  LoadPart load_part_ = LoadPart::pack;
  bool step_pending_ = false;       // drifted, its loads not all done
  std::int64_t pair_contacts_ = 0;  // of the step under way
  std::size_t next_band_ = 0;       // of the band part under way: the bands before it are done
  bool one_pair_kind_ = false;      // all particles of one mass, inertia and radius
  // Loads summed by the pair loop, one 32-byte record per particle.
  struct Load {
    double fx = 0, fy = 0, torque = 0, heat = 0;
  };
  std::vector<Load> load_;

  // Reused buffers (no allocation per step).
  struct PairRecord {
    std::int64_t a, b;
    double tx, ty, roll;
    friend bool operator<(const PairRecord& l, const PairRecord& r) {
      return l.a != r.a ? l.a < r.a : l.b < r.b;
    }
  };
  std::vector<PairRecord> old_pairs_, old_walls_;
  std::vector<std::uint32_t> order_;
  std::vector<std::vector<std::uint32_t>> list_buffers_;  // each thread's part of a list build
  // The lists before the rebuild, kept whole (their vectors swapped out, not copied), and the
  // particles' ids when they were built: a rebuild of the same particles carries the histories
  // over through order_, without sorting records by id (carry_histories).
  struct Lists {
    std::vector<std::uint32_t> nbr_offsets, nbr_partner, wall_offsets, wall_feature;
    std::vector<double> nbr_tx, nbr_ty, nbr_roll, wall_tx, wall_ty, wall_roll;
  };
  Lists old_lists_;
  std::vector<std::int64_t> list_ids_;
};

}  // namespace ember::dem
