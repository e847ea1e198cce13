// The gas half of `ember run` (docs/output.md): the coupled solver stepping the particles and
// the gas, and what it writes: the gas fields as a .vtu series (gas.pvd), the instantaneous
// series at the probe angles (probes.csv), the time-averaged profiles around the tube
// (tube_profile.csv) and the tube figures for summary.json; and its share of a checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "app/case_setup.hpp"
#include "app/snapshot_series.hpp"
#include "coupling/coupled_solver.hpp"
#include "coupling/tube_statistics.hpp"
#include "io/csv_series.hpp"
#include "io/restart.hpp"

namespace ember::app {

// The paper's probe angles (Figs. 5, 10, 13), degrees clockwise from the top of the tube.
inline constexpr std::array<double, 5> probe_angles{7.5, 52.5, 97.5, 142.5, 187.5};

class GasRun {
 public:
  // A new run (resume_from null) or one going on from a checkpoint's extras at `time`.
  GasRun(const CaseSetup& setup, dem::DemSolver& dem, const std::filesystem::path& output,
         double run_start_time, const io::RestartExtras* resume_from, double time);

  // One gas step (coupling.dem_steps DEM steps) and its outputs.
  void step();
  [[nodiscard]] coupling::CoupledSolver& solver() { return solver_; }
  [[nodiscard]] int dem_steps() const { return solver_.dem_steps(); }

  // Gas fields, statistics and output schedules, into a checkpoint's extras.
  void save(io::RestartExtras& extras) const;
  // tube_profile.csv with the averages so far (at checkpoints and at the end).
  void write_profile() const;
  // The last snapshot; the JSON members of summary.json (",\n"-joined, no braces).
  void finish();
  [[nodiscard]] std::string summary_json() const;
  // Seconds spent in the gas solver and in the exchange (locate, void fraction, forces).
  [[nodiscard]] std::string log_line() const;

 private:
  void sample();

  const CaseSetup& setup_;
  // mesh::mesh_fingerprint of the case's mesh: stored with the gas state, checked on resume.
  std::int64_t mesh_fingerprint_;
  std::filesystem::path output_;
  double run_start_time_;
  coupling::CoupledSolver solver_;
  std::optional<coupling::TubeStatistics> tube_;
  std::optional<io::CsvSeries> probes_;
  SnapshotSeries snapshots_;
  io::CsvSeries residuals_;  // gas_residuals.csv: one row per gas step
  double next_probe_ = 0;
  bool probes_tube_columns_ = true;  // probes.csv has the tube averages (not a legacy file)
  std::optional<coupling::TubeSample> last_;
  double output_seconds_ = 0;  // tube statistics, probes.csv and gas snapshots [s]
};

}  // namespace ember::app
