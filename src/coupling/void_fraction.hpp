// Void fraction of the gas in each CFD cell, Eq. 20 of the paper, in 2D: the cell volume is its
// area times the particle diameter d_p, and a particle that straddles cells counts in each by the
// share of it that lies there. The share is taken with a fixed set of equal-weight sample points
// over the particle's circle (a Vogel sunflower spiral, uniform in area), each located in its
// cell; a point outside the mesh (a particle pressed into a wall) counts in the cell of the
// particle's centre. The weights sum to one, so the particles' volume is conserved exactly: the
// sum over cells of solids volume equals the particles' total volume to round-off.
//
// Usage: VoidFraction vf(mesh, locator, {d_p, 0.3, 16}); vf.compute(particles);
// Threaded over blocks of particles (the same result on any number of threads). compute() is
// begin(), share_work() on a team, finish(); a caller may run the three itself so that a thread
// that comes free joins the work late (CoupledSolver::step: the gas's thread, when its step is
// done first).
// With settings.smoothing_width > 0 the solids fraction is then smoothed by diffusion over that
// width (coupling/smoothing.hpp), still conserving the solids volume to round-off; the shares
// (where each particle's reaction goes before its own smoothing) stay the overlap shares.
// Limitations: the share is exact in the limit of many sample points (16 give the
// cell shares to a few percent of a particle for cells larger than a particle).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/block_queue.hpp"
#include "coupling/cell_locator.hpp"
#include "coupling/smoothing.hpp"
#include "dem/particle_store.hpp"
#include "mesh/mesh.hpp"

namespace ember::coupling {

// Each particle's share of the cells it overlaps (the weights of its sample points), for the
// particles in their order at the last compute(): particle i's shares are entries
// offsets[i] .. offsets[i + 1] of cells and weights; the weights sum to one (no entries: the
// particle's centre is outside the mesh). The exchange spreads a particle's reaction on the gas
// with the same weights, so that drag acts where the solids are.
struct CellShares {
  std::vector<std::uint32_t> offsets;
  std::vector<int> cells;
  std::vector<double> weights;
};

struct VoidFractionSettings {
  double depth = 0;        // d_p: the depth of the 2D cells (Eq. 20) [m]
  double minimum = 0.3;    // lower bound of alpha_f, keeps the drag correlations finite
  int sample_points = 16;  // per particle
  // Width (standard deviation per direction) of the diffusion kernel the solids fraction is
  // smoothed with (coupling/smoothing.hpp) [m]; 0: none, each cell holds its shares only.
  double smoothing_width = 0;
};

class VoidFraction {
 public:
  VoidFraction(const mesh::Mesh& mesh, const CellLocator& locator, VoidFractionSettings settings);

  void compute(const dem::ParticleStore2& particles);

  // compute() in parts. begin() on one thread; then share_work() on any number of threads at
  // once, each taking blocks of particles until none is left; then finish() on one of them
  // (it waits for the blocks still in other threads' hands, then sums, smooths and bounds).
  // The particles may not change from begin() to finish().
  void begin(const dem::ParticleStore2& particles);
  void share_work();
  void finish();

  // Solids volume in each cell [m^3] (sums to the particles' volume), smoothed if the settings
  // ask for it.
  [[nodiscard]] const std::vector<double>& solids_volume() const { return solids_volume_; }
  // 1 - solids volume / (area d_p), bounded below by settings.minimum.
  [[nodiscard]] const std::vector<double>& void_fraction() const { return void_fraction_; }
  // The same before the bound (may be negative in cells smaller than a particle).
  [[nodiscard]] double unbounded_void_fraction(int cell) const;
  [[nodiscard]] const CellShares& shares() const { return shares_; }
  // Particles whose centre lies outside the mesh in the last compute() (not counted).
  [[nodiscard]] std::size_t particles_outside() const { return outside_; }
  // The smoothing of the solids fraction, for the exchange's fields to share; null if none.
  [[nodiscard]] const CellSmoothing* smoothing() const { return smoothing_.get(); }

 private:
  // One block's particles: their cells and weights in order, the count of each.
  struct Chunk {
    std::vector<int> cells;
    std::vector<double> weights;
    std::vector<std::uint32_t> counts;
    std::size_t outside = 0;
  };
  void shares_of(const dem::ParticleStore2& p, std::size_t i, Chunk& out);

  const mesh::Mesh& mesh_;
  const CellLocator& locator_;
  std::vector<Chunk> chunks_;  // one per block of kBlock particles
  // The blocks of the compute() under way (finish() rethrows a block's exception). Held by
  // pointer, so that a VoidFraction moves.
  const dem::ParticleStore2* particles_ = nullptr;
  std::unique_ptr<BlockQueue> queue_ = std::make_unique<BlockQueue>();
  VoidFractionSettings settings_;
  std::vector<Vec2> samples_;  // on the unit circle's disk
  std::vector<double> solids_volume_, void_fraction_;
  std::unique_ptr<CellSmoothing> smoothing_;  // a pointer: the factors do not move
  CellSmoothing::Work smoothing_work_;
  CellShares shares_;
  std::size_t outside_ = 0;
};

}  // namespace ember::coupling
