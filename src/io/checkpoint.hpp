// Checkpoints of a run (docs/run-control.md): a restart file (io/restart.hpp) with the contact
// histories and last loads (io/contact_history.hpp) and the run-control state needed to go on
// exactly: the step counters, where the run phase began, and the schedule of the outputs.
//
// Datasets beyond the restart file's, each of one entry, in group /run_control:
//   checkpoint_version (int64)   checkpoint_format_version below
//   run_step (int64)             steps of the run phase done (after filling)
//   snapshot_count (int64)       particle snapshots written so far (the next file's number)
//   run_start_time (float64)     simulated time at which the run phase began [s]
//   next_snapshot_time (float64) when the next particle snapshot is due [s]
//   settle_time, settle_mean_kinetic_energy (float64) the fill's result, for summary.json
// Files are named checkpoint_<step>.h5 (step: the solver's step count, 10 digits) and written
// atomically, so a crash leaves the previous checkpoints whole.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "io/restart.hpp"

namespace ember::io {

inline constexpr std::int64_t checkpoint_format_version = 1;

struct CheckpointState {
  std::int64_t run_step = 0;
  std::int64_t snapshot_count = 0;
  double run_start_time = 0;
  double next_snapshot_time = 0;
  double settle_time = 0;
  double settle_mean_kinetic_energy = 0;
  // A checkpoint written while the bed was being filled: the settling goes on when resumed.
  bool filling = false;
  std::int64_t settle_steps = 0;
  double settle_start_time = 0;
  double settle_peak_kinetic_energy = 0;

  bool operator==(const CheckpointState&) const = default;
};

struct CheckpointData {
  RestartData restart;  // particles, run info, extras (contacts, loads, run_control)
  CheckpointState state;
};

// `folder`/checkpoint_<step>.h5.
[[nodiscard]] std::filesystem::path checkpoint_path(const std::filesystem::path& folder,
                                                    std::int64_t step);

// The step in a checkpoint's file name; -1 if the name is not checkpoint_<step>.h5.
[[nodiscard]] std::int64_t checkpoint_step(const std::filesystem::path& path);

// Writes a checkpoint atomically: `extras` (io::resume_extras of the solver) plus the state.
void write_checkpoint(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                      const RestartInfo& info, RestartExtras extras, const CheckpointState& state);

// Reads a checkpoint. InputError naming the file when it is missing, damaged or truncated, of
// another restart or checkpoint format version, or a plain restart file (no /run_control).
[[nodiscard]] CheckpointData read_checkpoint(const std::filesystem::path& path);

// The checkpoints in `folder`, oldest (lowest step) first.
[[nodiscard]] std::vector<std::filesystem::path> list_checkpoints(
    const std::filesystem::path& folder);

// Deletes the temporaries (.checkpoint_<step>.h5.tmp<pid>) that processes no longer running left
// in `folder` when they were killed while writing a checkpoint.
void remove_stale_temporaries(const std::filesystem::path& folder);

// Deletes all but the newest `keep` checkpoints of `folder`, and stale temporaries.
void prune_checkpoints(const std::filesystem::path& folder, std::int64_t keep);

}  // namespace ember::io
