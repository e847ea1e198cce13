// `ember bench dem`: particle-steps per second of the DEM engine on the settled Case 1 bed, at
// rest and agitated by a vibrating bottom wall, on 1 and 2 threads; memory per particle; and,
// with --scaling, the cost per particle-step from 1e4 to 1e6 particles.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace ember::app {

struct BenchDemOptions {
  std::filesystem::path case_file = "cases/paper/case1_fill.yaml";
  std::filesystem::path bed = "runs/bench/case1_bed.h5";
  std::int64_t steps = 2000;
  int repeats = 3;
  std::vector<int> threads{1, 2};
  std::vector<std::string> states{"rest", "agitated"};
  bool scaling = false;
};

int bench_dem(const BenchDemOptions& options);

}  // namespace ember::app
