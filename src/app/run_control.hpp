// Requests that reach a running `ember run` from outside: signals and control files in the
// output folder (docs/run-control.md). The signal handlers only set atomic flags; the step loop
// polls them between steps, where the state is whole.
//   SIGUSR1, or a file `save_state`: write a checkpoint and go on.
//   SIGINT / SIGTERM, or a file `stop`: write a checkpoint and exit with code 4.
//   A second SIGINT or SIGTERM: exit at once with code 130, no checkpoint.
#pragma once

#include <filesystem>

namespace ember::app {

// The exit code of a run that stopped on request after writing its checkpoint.
inline constexpr int exit_stopped = 4;
// The exit code of a run aborted by a second SIGINT / SIGTERM.
inline constexpr int exit_aborted = 130;

enum class Request { none, save_state, stop };

class RunControl {
 public:
  // Installs the handlers (restored by the destructor) and watches `folder` for control files;
  // control files already there (left from an earlier run) are removed first.
  explicit RunControl(std::filesystem::path folder);
  RunControl(const RunControl&) = delete;
  RunControl& operator=(const RunControl&) = delete;
  ~RunControl();

  // What has been asked since the last call (stop wins over save); looks for the control files
  // only when `check_files` (a stat per file: call it every few hundred steps). A control file
  // found is removed.
  [[nodiscard]] Request poll(bool check_files);

 private:
  std::filesystem::path folder_;
};

}  // namespace ember::app
