// `ember bench cfd`: wall time of the gas step on the paper's bed-with-tube mesh (no particles,
// alpha_f = 1): SIMPLEC momentum and pressure, k-epsilon with wall functions and the energy
// equation, inlet 1.2 m/s at 273 K, tube at 373 K, time step 5e-5 s. Prints the median ms per
// step and ns per cell-step on each thread count, with the outer iterations, pressure solves,
// linear-solver tolerances and the continuity error. bench/openfoam_cfd.sh runs OpenFOAM's
// pimpleFoam on the same mesh and step beside it (docs/bench-cfd.md).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace ember::app {

struct BenchCfdOptions {
  std::filesystem::path mesh = "cases/paper/bed_with_tube.geo";
  double time_step = 5e-5;
  double inlet_speed = 1.2;
  int warmup = 200;  // untimed steps from the uniform start before each thread count
  int steps = 200;   // timed steps per measurement
  int repeats = 3;   // measurements; the median is reported
  int outer = 1;     // SIMPLEC iterations per step (PIMPLE's nOuterCorrectors)
  int non_orthogonal_correctors = 1;  // pressure solves per iteration = this + 1
  std::vector<int> threads{1, 2};
  std::string pressure_solver = "cg_lagged_cholesky";
  double pressure_tolerance = 1e-8;
  std::string momentum_solver = "bicgstab_diagonal";
  double momentum_tolerance = 1e-8;
  std::string scalar_solver = "bicgstab_diagonal";  // k, epsilon and T
  double scalar_tolerance = 1e-8;
};

int bench_cfd(const BenchCfdOptions& options);

}  // namespace ember::app
