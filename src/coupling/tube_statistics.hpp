// The tube's heat transfer around its surface, sampled after every gas step: per bin of
// TubeBins the local solids fraction, the gas-tube coefficient (Eq. 34, from the energy
// equation's wall heat flux) and the particle-tube coefficient (Eq. 35, from the contact
// conduction of Eqs. 16-17 averaged over the DEM sub-steps), both against T_bed
// (bed_gas_temperature); and their running time averages from a start time.
//
// The tube averages of the accumulated samples are also kept in blocks (batch means,
// core/batch_means.hpp) for the standard errors of their time averages.
//
// Usage: TubeStatistics t(solver, "tube", centre, 24, 373.0, block_samples); after each step:
//   const TubeSample s = t.sample(solver); if (time >= start) t.accumulate(s);
#pragma once

#include <string>
#include <vector>

#include "core/batch_means.hpp"
#include "coupling/coupled_solver.hpp"
#include "coupling/tube_bins.hpp"

namespace ember::coupling {

struct TubeSample {
  std::vector<double> solids_fraction, h_gas, h_particle;  // per bin
  double bed_temperature = 0;                              // T_bed [K]
};

class TubeStatistics {
 public:
  // `patch` is both the mesh patch and the DEM wall of the tube, held at wall_temperature;
  // `block_samples` accumulated samples make a block of the standard errors.
  TubeStatistics(const CoupledSolver& solver, const std::string& patch, const Vec2& centre,
                 int bins, double wall_temperature, std::int64_t block_samples);

  [[nodiscard]] TubeSample sample(const CoupledSolver& solver) const;
  void accumulate(const TubeSample& s);

  // Time averages of the samples accumulated so far (zeros before the first).
  [[nodiscard]] TubeSample mean() const;
  [[nodiscard]] std::int64_t samples() const { return count_; }
  // Area-weighted mean over the tube of a per-bin quantity.
  [[nodiscard]] double tube_average(const std::vector<double>& per_bin) const;
  [[nodiscard]] const TubeBins& bins() const { return bins_; }
  [[nodiscard]] double wall_temperature() const { return wall_temperature_; }

  // The running sums, for checkpoints: [solids fraction, h gas, h particle] per bin, T_bed.
  [[nodiscard]] std::vector<double> sums() const;
  void restore(const std::vector<double>& sums, std::int64_t count);

  // The tube averages of solids fraction, h gas and h particle per accumulated sample, in
  // blocks: standard_error() of their time averages (NaN below two blocks).
  [[nodiscard]] const BatchMeans<3>& blocks() const { return blocks_; }
  BatchMeans<3>& blocks() { return blocks_; }

 private:
  TubeBins bins_;
  unsigned tube_wall_ = 0;
  double wall_temperature_;
  TubeSample sum_;
  std::int64_t count_ = 0;
  BatchMeans<3> blocks_;
};

}  // namespace ember::coupling
