// The gas energy equation, the paper's Eq. 23 with alpha_f, for constant c_f:
//   d(alpha rho c_f T)/dt + div(alpha rho c_f u T) = div(alpha (k_f + c_f mu_t / Pr_t) grad T)
//                                                    + Q_fp                        (Eq. 23)
// solved divided by c_f with the ScalarTransport machinery: diffusivity alpha (k_f/c_f +
// mu_t/Pr_t) per face (Pr_t 0.85), per-volume source Q_fp / c_f with Q_fp the heat the
// particles give the gas (Eq. 33, filled by the coupling; heat_source()).
// Walls: `fixed_temperature` (with the thermal wall function of Jayatilleke (1969) when the
// turbulence model is k-epsilon: turbulence.hpp, TurbulenceModel::thermal_wall_diffusivity)
// and `adiabatic`; `inlet` (fixed temperature) and `outlet` (zero gradient).
// wall_heat_flux() gives the heat flow [W per m depth in 2D] into the gas through every
// boundary face, the very flux the matrix contains, from which the tube's gas-side heat
// transfer coefficient is built.
//
// Usage (YAML, when the case file grows a gas block):
//   energy: {specific_heat: 1006, conductivity: 0.0257, prandtl_turbulent: 0.85,
//            boundaries: {inlet: {type: inlet, temperature: 293}, tube: {type:
//            fixed_temperature, temperature: 353}, walls: {type: adiabatic}, outlet: {type:
//            outlet}}}
#pragma once

#include <string>
#include <vector>

#include "cfd/scalar_transport.hpp"
#include "cfd/simplec.hpp"
#include "cfd/turbulence.hpp"

namespace ember::cfd {

struct ThermalProperties {
  double specific_heat = 1006.0;  // c_f [J/(kg K)]
  double conductivity = 0.0257;   // k_f [W/(m K)]
  double prandtl_turbulent = 0.85;
};

struct ThermalBoundarySpec {
  std::string patch;
  std::string type;  // fixed_temperature | adiabatic | inlet | outlet
  double temperature = 0.0;
};

class EnergySolver {
 public:
  EnergySolver(const mesh::Mesh& m, FluidProperties fluid, ThermalProperties thermal,
               const std::vector<ThermalBoundarySpec>& boundaries,
               ScalarTransportSettings settings = {});

  [[nodiscard]] CellScalarField& temperature() { return t_.values(); }
  [[nodiscard]] const CellScalarField& temperature() const { return t_.values(); }
  // Q_fp per volume [W/m^3] (Eq. 33).
  [[nodiscard]] CellScalarField& heat_source() { return q_; }

  // One assemble-and-solve pass with the flow's mass flux and void fraction and the model's
  // mu_t (turbulence may be null: laminar); time_step 0 is steady. Returns the residual before
  // the solve for a steady pass, NaN for a transient one (not computed: no one reads it).
  double iterate(const FlowSolver& flow, const TurbulenceModel* turbulence, double time_step = 0.0);
  // iterate() in its two parts: the face diffusivity alpha (k_f/c_f + mu_t/Pr_t) from the flow's
  // void fraction and the model's mu_t and wall function, then the assembly and solve with the
  // flow's mass flux. Once the diffusivity is taken the pass reads nothing of the turbulence
  // model, so that transport() may run beside the model's correct() (CoupledSolver::step).
  void take_diffusivity(const FlowSolver& flow, const TurbulenceModel* turbulence);
  double transport(const FlowSolver& flow, double time_step);
  // Steady passes until the residual is below tolerance; returns the count (RunError if not).
  int solve_steady(const FlowSolver& flow, const TurbulenceModel* turbulence, double tolerance,
                   int max_iterations);
  void begin_time_step() { t_.store_old(); }

  // Heat flow into the gas through every boundary face [W, per m depth in 2D], from the last
  // iterate() (conduction only; convection through inlets and outlets is not in it).
  [[nodiscard]] std::vector<double> wall_heat_flux() const;
  [[nodiscard]] std::vector<double> boundary_temperature() const { return t_.boundary_values(); }
  // With ScalarTransportSettings::report_final_residual: the normalised residual after the last
  // solve.
  [[nodiscard]] double final_residual() const { return t_.last_final_residual(); }

 private:
  const mesh::Mesh* mesh_;
  FluidProperties fluid_;
  ThermalProperties thermal_;
  ScalarTransport t_;
  CellScalarField q_;
  FaceScalarField gamma_;  // of the last iterate, alpha included
  struct Workspace {       // iterate()'s fields, kept from one step to the next
    FaceScalarField alpha_f, mu_t_f;
    CellScalarField source, rho_alpha, rho_alpha_old;
  } work_;
};

}  // namespace ember::cfd
