#include "app/bench_cfd.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <memory>

#include "cfd/energy.hpp"
#include "cfd/simplec.hpp"
#include "cfd/turbulence.hpp"
#include "core/error.hpp"
#include "core/timer.hpp"
#include "mesh/gmsh_reader.hpp"

namespace ember::app {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The paper's gas (DESIGN.md, Table 2): air.
constexpr double kDensity = 1.225, kViscosity = 1.72e-5;
constexpr double kSpecificHeat = 1006.0, kConductivity = 0.0242;
constexpr double kInletTemperature = 273.0, kTubeTemperature = 373.0;
// Inlet turbulence: 5 % intensity, length scale 10 % of the bed width (bench/openfoam_cfd.sh
// sets the same k and epsilon).
constexpr double kIntensity = 0.05, kLengthScale = 0.015;

// The gas of the bed without particles: flow, k-epsilon and energy on one mesh.
struct Gas {
  std::unique_ptr<cfd::FlowSolver> flow;
  std::unique_ptr<cfd::TurbulenceModel> turbulence;
  std::unique_ptr<cfd::EnergySolver> energy;
  int momentum_iterations = 0, pressure_iterations = 0;  // linear iterations, summed

  // One gas step as the coupled run takes it: SIMPLEC (`outer` iterations), then k-epsilon
  // and the energy equation once with the new fluxes (PIMPLE's turbulence on the final
  // iteration).
  void step(double dt, int outer) {
    turbulence->begin_time_step();
    energy->begin_time_step();
    flow->advance(dt, outer);
    turbulence->correct(*flow, dt);
    energy->iterate(*flow, turbulence.get(), dt);
    momentum_iterations += flow->last_report().momentum_iterations;
    pressure_iterations += flow->last_report().pressure_iterations;
  }
};

Gas make_gas(const mesh::Mesh& m, const BenchCfdOptions& o, bool report_residuals = false) {
  const cfd::FluidProperties fluid{kDensity, kViscosity};
  cfd::FlowSettings flow;
  flow.convection = "linear_upwind";
  // Transient steps of a Courant number well below 1: no under-relaxation (PIMPLE's final
  // iteration is not relaxed either).
  flow.velocity_relaxation = 1.0;
  flow.pressure_relaxation = 1.0;
  flow.non_orthogonal_correctors = o.non_orthogonal_correctors;
  flow.momentum_solver = {o.momentum_solver, o.momentum_tolerance, 1000};
  flow.pressure_solver = {o.pressure_solver, o.pressure_tolerance, 4000};
  flow.report_final_residuals = report_residuals;
  const Vec3 inlet{{0.0, o.inlet_speed, 0.0}};
  Gas gas;
  gas.flow = std::make_unique<cfd::FlowSolver>(
      m, fluid,
      std::vector<cfd::FlowBoundarySpec>{{"inlet", "velocity_inlet", inlet, 0.0, nullptr},
                                         {"outlet", "pressure_outlet", {}, 0.0, nullptr},
                                         {"walls", "no_slip_wall", {}, 0.0, nullptr},
                                         {"tube", "no_slip_wall", {}, 0.0, nullptr}},
      flow);
  cfd::TurbulenceSettings turbulence;
  turbulence.relaxation = 1.0;
  turbulence.solver = {o.scalar_solver, o.scalar_tolerance, 1000};
  turbulence.report_final_residuals = report_residuals;
  gas.turbulence =
      cfd::make_turbulence_model("k_epsilon", m, fluid,
                                 {{"inlet", "inlet", o.inlet_speed, kIntensity, kLengthScale},
                                  {"outlet", "outlet"},
                                  {"walls", "wall"},
                                  {"tube", "wall"}},
                                 turbulence);
  const cfd::InletTurbulence in = cfd::inlet_turbulence(o.inlet_speed, kIntensity, kLengthScale);
  gas.turbulence->initialise(in.k, in.epsilon);
  cfd::ScalarTransportSettings energy;
  energy.convection = "linear_upwind";
  energy.solver = {o.scalar_solver, o.scalar_tolerance, 1000};
  energy.relaxation = 1.0;
  energy.report_final_residual = report_residuals;
  gas.energy = std::make_unique<cfd::EnergySolver>(
      m, fluid, cfd::ThermalProperties{kSpecificHeat, kConductivity, 0.85},
      std::vector<cfd::ThermalBoundarySpec>{{"inlet", "inlet", kInletTemperature},
                                            {"outlet", "outlet", 0.0},
                                            {"walls", "adiabatic", 0.0},
                                            {"tube", "fixed_temperature", kTubeTemperature}},
      energy);
  std::fill(gas.energy->temperature().begin(), gas.energy->temperature().end(), kInletTemperature);
  // Uniform start at the inlet velocity (OpenFOAM's case starts the same way).
  for (auto& u : gas.flow->velocity()) u = inlet;
  gas.flow->initialise_flux();
  return gas;
}

// Largest cell Courant number, dt sum_f |F_f| / (2 rho V).
double courant(const cfd::FlowSolver& flow, double dt) {
  const mesh::Mesh& m = flow.mesh();
  std::vector<double> sum(m.n_cells(), 0.0);
  for (int f = 0; f < m.n_faces(); ++f) {
    const double a = std::abs(flow.mass_flux()[f]);
    sum[m.owner[f]] += a;
    if (f < m.n_internal_faces()) sum[m.neighbour[f]] += a;
  }
  double worst = 0.0;
  for (int c = 0; c < m.n_cells(); ++c) {
    worst = std::max(worst, dt * sum[c] / (2.0 * kDensity * m.cell_volumes[c]));
  }
  return worst;
}

}  // namespace

int bench_cfd(const BenchCfdOptions& o) {
  if (o.steps < 1 || o.repeats < 1 || o.outer < 1 || o.warmup < 0 || o.threads.empty()) {
    throw InputError("bench cfd: steps, repeats and outer must be positive, warmup not negative");
  }
  const mesh::Mesh m = mesh::load_mesh(o.mesh);
  const int nc = m.n_cells();
  std::cout << fmt::format(
      "CFD benchmark: {} ({} cells, {} faces), air, inlet {:g} m/s at {:g} K, tube {:g} K, "
      "k-epsilon + wall functions, energy on, alpha_f = 1, no particles\n",
      o.mesh.string(), nc, m.n_faces(), o.inlet_speed, kInletTemperature, kTubeTemperature);
  std::cout << fmt::format(
      "time step {:g} s; per step: {} SIMPLEC iteration(s) x {} pressure solve(s) "
      "({} non-orthogonal corrector(s)), then k, epsilon and T once; convection linear_upwind "
      "(U, T), upwind (k, epsilon); no under-relaxation\n",
      o.time_step, o.outer, o.non_orthogonal_correctors + 1, o.non_orthogonal_correctors);
  std::cout << fmt::format(
      "linear solvers (relative tolerance |b - Ax|_2 / |b|_2): pressure {} {:.0e}, momentum {} "
      "{:.0e}, k/epsilon/T {} {:.0e}\n",
      o.pressure_solver, o.pressure_tolerance, o.momentum_solver, o.momentum_tolerance,
      o.scalar_solver, o.scalar_tolerance);
  std::cout << fmt::format("{} warm-up steps, then {} timed steps x {} repeats, median\n", o.warmup,
                           o.steps, o.repeats);
  std::cout << fmt::format("{:>8} {:>10} {:>14} {:>10} {:>10} {:>12} {:>8}\n", "threads", "ms/step",
                           "ns/cell-step", "mom it/st", "p it/st", "continuity", "Co max");
  for (int t : o.threads) {
    omp_set_num_threads(t);
    Gas gas = make_gas(m, o);
    for (int s = 0; s < o.warmup; ++s) gas.step(o.time_step, o.outer);
    std::vector<double> per_step;
    gas.momentum_iterations = gas.pressure_iterations = 0;
    for (int r = 0; r < o.repeats; ++r) {
      Stopwatch sw;
      for (int s = 0; s < o.steps; ++s) gas.step(o.time_step, o.outer);
      per_step.push_back(sw.seconds() / o.steps);
    }
    const double ms = 1e3 * median(per_step);
    const double timed = static_cast<double>(o.steps) * o.repeats;
    const double continuity = gas.flow->continuity_error();
    std::cout << fmt::format("{:>8} {:>10.3f} {:>14.1f} {:>10.1f} {:>10.1f} {:>12.2e} {:>8.3f}\n",
                             t, ms, 1e6 * ms / nc, gas.momentum_iterations / timed,
                             gas.pressure_iterations / timed, continuity,
                             courant(*gas.flow, o.time_step));
    // One machine-readable line per thread count (bench/openfoam_cfd.sh reads these).
    std::cout << fmt::format(
        "ember-bench cfd threads={} ms_per_step={:.6g} ns_per_cell_step={:.6g} cells={} "
        "continuity={:.3e}\n",
        t, ms, 1e6 * ms / nc, nc, continuity);
  }
  // The residuals the solves leave, normalised as OpenFOAM normalises its "Final residual"
  // (sum |b - A x| / (sum |A x - A xbar| + |b - A xbar|)), from an untimed run of the same
  // steps with the reports on: the figures to hold against pimpleFoam's tolerances.
  Gas check = make_gas(m, o, true);
  std::vector<double> worst(6, 0.0);  // U, p, k, epsilon, T, continuity
  for (int s = 0; s < o.warmup + o.steps; ++s) {
    check.step(o.time_step, o.outer);
    if (s < o.warmup) continue;
    const cfd::FlowIterationReport& r = check.flow->last_report();
    const std::vector<double> ke = check.turbulence->final_residuals();
    const std::array<double, 6> now{
        r.momentum_final_residual,      r.pressure_final_residual, ke[0], ke[1],
        check.energy->final_residual(), r.continuity_error};
    for (std::size_t i = 0; i < worst.size(); ++i) worst[i] = std::max(worst[i], now[i]);
  }
  std::cout << fmt::format(
      "largest final residuals over {} steps (OpenFOAM's normalisation): U {:.1e}, p {:.1e}, "
      "k {:.1e}, epsilon {:.1e}, T {:.1e}; continuity error {:.1e}\n",
      o.steps, worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]);
  return 0;
}

}  // namespace ember::app
