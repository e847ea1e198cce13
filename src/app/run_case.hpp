// `ember run`: fill or read the bed, step it, and write what the case asks for; checkpoints,
// resume, save-state / stop requests, failure checks and progress (docs/run-control.md).
#pragma once

#include <filesystem>

#include "app/case_setup.hpp"

namespace ember::app {

struct RunOptions {
  std::filesystem::path output;
  bool overwrite = false;
  // A checkpoint to go on from (ember run --restart, ember resume); empty: a new run.
  std::filesystem::path restart;
  // Stop with a checkpoint (exit code 4) once the run phase reaches this simulated time [s];
  // negative: run to run.end_time.
  double until = -1;
};

// Returns the process exit code: 0 done, 4 stopped on request with a checkpoint written;
// throws ember::InputError / ember::RunError on failure.
int run_case(const CaseSetup& setup, const RunOptions& options);

// The newest checkpoint of an output folder; InputError if it has none.
std::filesystem::path newest_checkpoint(const std::filesystem::path& folder);

// The case a checkpoint was written from, as a case file in `folder` (its resolved text, with
// absolute paths), ready for prepare_case(): `ember resume` needs nothing else.
std::filesystem::path case_of_checkpoint(const std::filesystem::path& checkpoint,
                                         const std::filesystem::path& folder);

}  // namespace ember::app
