#include "io/checkpoint.hpp"

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <string_view>
#include <utility>

#include "core/error.hpp"

namespace ember::io {
namespace {

constexpr std::string_view prefix = "checkpoint_";
constexpr std::string_view suffix = ".h5";

// The step of a checkpoint file name, or -1 if the name is not one.
std::int64_t step_of(const std::string& name) {
  if (name.size() <= prefix.size() + suffix.size() || !name.starts_with(prefix) ||
      !name.ends_with(suffix)) {
    return -1;
  }
  const char* first = name.data() + prefix.size();
  const char* last = name.data() + name.size() - suffix.size();
  std::int64_t step = -1;
  const auto [end, ec] = std::from_chars(first, last, step);
  return ec == std::errc{} && end == last ? step : -1;
}

}  // namespace

std::int64_t checkpoint_step(const std::filesystem::path& path) {
  return step_of(path.filename().string());
}

std::filesystem::path checkpoint_path(const std::filesystem::path& folder, std::int64_t step) {
  return folder / fmt::format("checkpoint_{:010d}.h5", step);
}

void write_checkpoint(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                      const RestartInfo& info, RestartExtras extras, const CheckpointState& s) {
  extras.integer["run_control/checkpoint_version"] = {checkpoint_format_version};
  extras.integer["run_control/run_step"] = {s.run_step};
  extras.integer["run_control/snapshot_count"] = {s.snapshot_count};
  extras.real["run_control/run_start_time"] = {s.run_start_time};
  extras.real["run_control/next_snapshot_time"] = {s.next_snapshot_time};
  extras.real["run_control/settle_time"] = {s.settle_time};
  extras.real["run_control/settle_mean_kinetic_energy"] = {s.settle_mean_kinetic_energy};
  extras.integer["run_control/filling"] = {s.filling ? 1 : 0};
  extras.integer["run_control/settle_steps"] = {s.settle_steps};
  extras.real["run_control/settle_start_time"] = {s.settle_start_time};
  extras.real["run_control/settle_peak_kinetic_energy"] = {s.settle_peak_kinetic_energy};
  write_restart(path, particles, info, extras);
}

CheckpointData read_checkpoint(const std::filesystem::path& path) {
  CheckpointData d;
  d.restart = read_restart(path);
  const RestartExtras& e = d.restart.extras;
  const std::string file = path.string();
  const auto integer = [&](const char* name) {
    return e.integer_values(name, file,
                            ": not an ember checkpoint, or a damaged one (a packed-bed restart "
                            "file is read with restart.read in the case, not resumed)",
                            1)[0];
  };
  const auto real = [&](const char* name) { return e.real_values(name, file, "", 1)[0]; };
  const std::int64_t version = integer("run_control/checkpoint_version");
  if (version != checkpoint_format_version) {
    throw InputError(
        fmt::format("{}: checkpoint_version {} is not supported (this ember reads version {})",
                    file, version, checkpoint_format_version));
  }
  d.state.run_step = integer("run_control/run_step");
  d.state.snapshot_count = integer("run_control/snapshot_count");
  d.state.run_start_time = real("run_control/run_start_time");
  d.state.next_snapshot_time = real("run_control/next_snapshot_time");
  d.state.settle_time = real("run_control/settle_time");
  d.state.settle_mean_kinetic_energy = real("run_control/settle_mean_kinetic_energy");
  // Checkpoints of the run phase written before fills were checkpointed lack the fill's
  // datasets: they were not written while filling.
  if (e.integer.contains("run_control/filling")) {
    d.state.filling = integer("run_control/filling") != 0;
    d.state.settle_steps = integer("run_control/settle_steps");
    d.state.settle_start_time = real("run_control/settle_start_time");
    d.state.settle_peak_kinetic_energy = real("run_control/settle_peak_kinetic_energy");
  }
  return d;
}

std::vector<std::filesystem::path> list_checkpoints(const std::filesystem::path& folder) {
  std::vector<std::pair<std::int64_t, std::filesystem::path>> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (!entry.is_regular_file()) continue;
    const std::int64_t step = step_of(entry.path().filename().string());
    if (step >= 0) found.emplace_back(step, entry.path());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::filesystem::path> paths;
  for (auto& [step, p] : found) paths.push_back(std::move(p));
  return paths;
}

void remove_stale_temporaries(const std::filesystem::path& folder) {
  std::error_code ec;
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    // ".checkpoint_<step>.h5.tmp<pid>": atomic_temporary_path() of a checkpoint.
    const auto tmp = name.rfind(".tmp");
    if (!name.starts_with(".") || tmp == std::string::npos ||
        step_of(name.substr(1, tmp - 1)) < 0) {
      continue;
    }
    int pid = 0;
    const char* first = name.data() + tmp + 4;
    const char* last = name.data() + name.size();
    const auto [end, parsed] = std::from_chars(first, last, pid);
    if (parsed != std::errc{} || end != last || pid <= 0) continue;
    // A process that is gone left it (killed while writing); a live one may be writing it.
    if (pid != ::getpid() && ::kill(pid, 0) != 0 && errno == ESRCH) stale.push_back(entry.path());
  }
  for (const auto& path : stale) std::filesystem::remove(path, ec);
}

void prune_checkpoints(const std::filesystem::path& folder, std::int64_t keep) {
  remove_stale_temporaries(folder);
  const auto all = list_checkpoints(folder);
  const auto n = static_cast<std::int64_t>(all.size());
  for (std::int64_t k = 0; k + keep < n; ++k) {
    std::error_code ec;
    std::filesystem::remove(all[static_cast<std::size_t>(k)], ec);
  }
}

}  // namespace ember::io
