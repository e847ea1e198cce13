// The restart file (HDF5): the packed bed that a fill run leaves for the fluidization runs (the
// paper's "restart file"), and the seed of the full checkpoints to come.
//
// Layout, format_version 1:
//   /                 attributes format = "ember-restart", format_version = 1, dimension = 2
//   /particles/       1D datasets, one entry per particle: id (int64), x, y, vx, vy, omega,
//                     radius, mass, inertia, heat_capacity, temperature (float64, SI units)
//   /run              attributes time [s], step, case_name, case_text (the case's YAML)
//   /<group>/<name>   extra 1D float64 or int64 datasets (RestartExtras), e.g. /contacts/...
// Loads (force, torque, heat rates, external loads) are not stored: the first step rebuilds them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "dem/particle_store.hpp"

namespace ember::io {

inline constexpr std::int64_t restart_format_version = 1;

struct RestartInfo {
  double time = 0.0;      // simulated time [s]
  std::int64_t step = 0;  // DEM step count
  std::string case_name;
  std::string case_text;  // YAML of the case that wrote the file
};

// Named extra 1D arrays beside the particles, keyed by their path in the file without the
// leading '/' ("contacts/overlap"); any group except particles/ and run/.
struct RestartExtras {
  std::map<std::string, std::vector<double>> real;
  std::map<std::string, std::vector<std::int64_t>> integer;

  // The values of dataset `name`, or InputError "<file>: dataset /<name> is missing<why>"
  // (no "<file>: " when file is empty); with length >= 0 it must hold that many values.
  [[nodiscard]] const std::vector<double>& real_values(const std::string& name,
                                                       const std::string& file,
                                                       std::string_view why = "",
                                                       std::ptrdiff_t length = -1) const;
  [[nodiscard]] const std::vector<std::int64_t>& integer_values(const std::string& name,
                                                                const std::string& file,
                                                                std::string_view why = "",
                                                                std::ptrdiff_t length = -1) const;

  bool operator==(const RestartExtras&) const = default;
};

struct RestartData {
  dem::ParticleStore<2> particles;  // loads zero
  RestartInfo info;
  RestartExtras extras;
};

// Writes the particles, the run information and the extras to `path`, atomically (a crash
// leaves the previous file). Values are stored bit for bit. Throws ember::Error if an extra's
// name is not allowed or the file cannot be written.
void write_restart(const std::filesystem::path& path, const dem::ParticleStore<2>& particles,
                   const RestartInfo& info, const RestartExtras& extras = {});

// Reads a file written by write_restart. Throws ember::InputError naming the file when it is
// missing, not HDF5 or damaged, not an ember restart file, of an unsupported format_version or
// dimension, missing a dataset or an attribute, or when the particle datasets differ in length.
[[nodiscard]] RestartData read_restart(const std::filesystem::path& path);

}  // namespace ember::io
