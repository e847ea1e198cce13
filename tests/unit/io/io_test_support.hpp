// Helpers shared by the io tests: a fresh folder per test, small particle stores, file reading.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dem/particle_store.hpp"

namespace ember::io::test {

// An empty folder named after the running test, so tests may run in parallel processes.
inline std::filesystem::path fresh_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto folder =
      std::filesystem::temp_directory_path() /
      (std::string("ember_test_io_") + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

inline std::string read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// n particles with distinct, awkward values (not round in binary) in every array.
inline dem::ParticleStore<2> sample_particles(std::size_t n) {
  dem::ParticleStore<2> p;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    p.add(1000 + static_cast<std::int64_t>(i) * 7, Vec2{{0.01 + 0.1 * s / 3.0, 0.2 - s / 7e3}},
          5e-4 + s * 1e-7, 1.36e-6 + s / 3e9, 1.36e-13 / 3.0, 1.089e-3 + s * 1e-9, 273.15 + s / 9);
    p.v[0][i] = 0.1 * s - 1.0 / 3.0;
    p.v[1][i] = -0.2 * s + 1e-300;
    p.omega[i] = 12.5 * s - 1.0 / 7.0;
  }
  return p;
}

}  // namespace ember::io::test
