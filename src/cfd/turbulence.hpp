// Turbulence: the standard k-epsilon model of Launder & Spalding (1974) with alpha_f, the
// paper's Eqs. 21-22,
//   d(alpha rho k)/dt + div(alpha rho u k) = div(alpha (mu + mu_t/sigma_k) grad k)
//                                            + alpha G_k - alpha rho eps               (Eq. 21)
//   d(alpha rho eps)/dt + div(alpha rho u eps) = div(alpha (mu + mu_t/sigma_eps) grad eps)
//                                            + alpha eps/k (c1 G_k - c2 rho eps)      (Eq. 22)
//   mu_t = rho c_mu k^2 / eps,  G_k = mu_t S^2,  S^2 = 2 S_ij S_ij,
// and the standard wall functions of Launder & Spalding (1974) (Versteeg & Malalasekera 2007,
// Sec. 3.7 and 9.11): in a wall cell at distance y, with u_k = c_mu^(1/4) k_P^(1/2) and
// y+ = rho u_k y / mu,
//   momentum   tau_w = rho u_k kappa u_P / ln(E y+) for y+ above the sublayer limit (laminar
//              tau_w = mu u_P / y below it), applied as the wall-face viscosity
//              mu_w = mu y+ kappa / ln(E y+) (OpenFOAM's nutkWallFunction);
//   k          zero normal gradient; production in the wall cell G_k = tau_w u_k / (kappa y);
//   epsilon    fixed in the wall cell, eps_P = c_mu^(3/4) k_P^(3/2) / (kappa y).
// Inlet k and epsilon from an intensity and a length scale: k = 3/2 (U I)^2,
// eps = c_mu^(3/4) k^(3/2) / l (Versteeg & Malalasekera Sec. 9.10).
//
// Models sit behind TurbulenceModel, chosen by name (registry rows `laminar`, `k_epsilon`):
// correct(flow) solves the model's equations with the flow's current fields and writes
// mu_eff = mu + mu_t into flow.effective_viscosity(). A SIMPLEC iteration and one correct() make
// one outer iteration.
//
// Usage (YAML, when the case file grows a gas block):
//   turbulence: {model: k_epsilon, boundaries: {inlet: {type: inlet, speed: 1.2, intensity: 0.05,
//                length_scale: 0.005}, outlet: {type: outlet}, walls: {type: wall}}}
// Limitations: k and epsilon are convected with first-order upwind (bounded; the issue's
// linear_upwind would need a limiter first); no low-Re or buoyancy terms.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cfd/fields.hpp"
#include "cfd/linear_solver.hpp"
#include "cfd/simplec.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

struct KEpsilonConstants {
  double c_mu = 0.09;  // Launder & Spalding (1974), Table 2.1 of Versteeg & Malalasekera
  double c1 = 1.44;
  double c2 = 1.92;
  double sigma_k = 1.0;
  double sigma_eps = 1.3;
  double kappa = 0.41;  // von Karman constant of the log law
  double e = 9.8;       // log-law roughness parameter, smooth walls
};

// ---- pure functions of the wall treatment (the tests call them) ----------------------------

// u+ = ln(E y+) / kappa, the log law (Versteeg & Malalasekera Eq. 3.49).
[[nodiscard]] double log_law_u_plus(double y_plus, double kappa = 0.41, double e = 9.8);
// The y+ where the sublayer u+ = y+ meets the log law: 11.53 for kappa 0.41, E 9.8 (the
// switch of the wall functions; Versteeg & Malalasekera quote 11.63 for E 9.793).
[[nodiscard]] double log_law_switch_y_plus(double kappa = 0.41, double e = 9.8);
// u+ of the two-layer wall law: y+ below the switch, the log law above.
[[nodiscard]] double wall_function_u_plus(double y_plus, double kappa = 0.41, double e = 9.8);
// The wall-face effective viscosity mu_w with tau_w = mu_w u_P / y: mu y+ / u+(y+).
[[nodiscard]] double wall_function_viscosity(double mu, double y_plus, double kappa = 0.41,
                                             double e = 9.8);
// eps_P = c_mu^(3/4) k^(3/2) / (kappa y).
[[nodiscard]] double wall_function_epsilon(double k, double y, double c_mu = 0.09,
                                           double kappa = 0.41);

struct InletTurbulence {
  double k = 0.0;
  double epsilon = 0.0;
};
// k = 3/2 (U I)^2, eps = c_mu^(3/4) k^(3/2) / l.
[[nodiscard]] InletTurbulence inlet_turbulence(double speed, double intensity, double length_scale,
                                               double c_mu = 0.09);

// Jayatilleke's (1969) sublayer resistance P(Pr / Pr_t) = 9.24 ((Pr/Pr_t)^(3/4) - 1)
// (1 + 0.28 exp(-0.007 Pr/Pr_t)) (Versteeg & Malalasekera Eq. 3.57 / 9.24).
[[nodiscard]] double jayatilleke_p(double prandtl, double prandtl_turbulent);
// T+ = rho c_p u_k (T_w - T_P) / q_w of the thermal wall function: Pr y+ in the conductive
// sublayer, Pr_t (u+ + P) above it; the switch is where the two meet.
[[nodiscard]] double thermal_wall_function_t_plus(double y_plus, double prandtl,
                                                  double prandtl_turbulent, double kappa = 0.41,
                                                  double e = 9.8);

// The k-epsilon production per unit mu_t from the velocity gradient (rows: grad of u_x, u_y,
// u_z), in `dim` dimensions: the standard S^2 = 2 S_ij S_ij, or Kato and Launder's (1993) S Omega
// with Omega^2 = 2 Omega_ij Omega_ij. The two agree in simple shear; in pure strain, as at a
// stagnation point, Kato-Launder's is zero, which keeps the standard model from piling up k
// where the flow meets a body (the stagnation-point anomaly, Durbin 1996).
[[nodiscard]] double production_per_turbulent_viscosity(const std::array<Vec3, 3>& grad, int dim,
                                                        bool kato_launder);

// ---- models --------------------------------------------------------------------------------

// Turbulence conditions per patch: `inlet` (fixed k, eps from speed, intensity, length scale),
// `outlet` and `symmetry` (zero gradient), `wall` (wall functions).
struct TurbulenceBoundarySpec {
  std::string patch;
  std::string type;
  double speed = 0.0;
  double intensity = 0.05;
  double length_scale = 0.01;
};

struct TurbulenceSettings {
  KEpsilonConstants constants{};
  double relaxation = 0.7;  // of k and epsilon (implicit, Patankar)
  LinearSolverSettings solver{"bicgstab_diagonal", 1e-8, 1000};
  double k_min = 1e-10;  // bounds: k, eps >= these
  double epsilon_min = 1e-12;
  // G_k <= production_limit rho eps (Menter's limiter, 10) and mu_t <= viscosity_ratio_limit mu.
  double production_limit = 10.0;
  double viscosity_ratio_limit = 1e5;
  bool report_final_residuals = false;  // fill final_residuals() (a matrix product per solve)
};

class TurbulenceModel {
 public:
  virtual ~TurbulenceModel() = default;
  // Initial fields (uniform) before the first correct(); the laminar model ignores it.
  virtual void initialise(double k, double epsilon) = 0;
  // Solve the model's equations once with the flow's current velocity and mass flux (time_step
  // 0: steady) and write mu_eff into flow.effective_viscosity().
  virtual void correct(FlowSolver& flow, double time_step = 0.0) = 0;
  // Start of an implicit Euler step (k_old <- k ...).
  virtual void begin_time_step() = 0;
  // A resumed run: k and epsilon as saved (mu_t follows); the laminar model ignores it.
  virtual void restore(const CellScalarField& k, const CellScalarField& epsilon) = 0;
  [[nodiscard]] virtual const CellScalarField& turbulent_viscosity() const = 0;
  // k and epsilon (empty for the laminar model).
  [[nodiscard]] virtual const CellScalarField& k() const = 0;
  [[nodiscard]] virtual const CellScalarField& epsilon() const = 0;
  // Thermal wall function: on the model's wall faces, overwrite gamma (the energy equation's
  // face diffusivity k_eff / c_p, without alpha) by rho u_k y / T+, so that the wall heat flux
  // c_p gamma (T_w - T_P) / y is q_w = rho c_p u_k (T_w - T_P) / T+. Laminar: leaves it.
  virtual void thermal_wall_diffusivity(double prandtl, double prandtl_turbulent,
                                        std::span<double> gamma) const = 0;
  // Wall shear stress magnitude on every boundary face (0 off the walls) [Pa].
  [[nodiscard]] virtual std::vector<double> wall_shear_stress(const FlowSolver& flow) const = 0;
  // With TurbulenceSettings::report_final_residuals: the normalised residual after the last
  // solve of each of the model's equations (k, epsilon); empty for the laminar model.
  [[nodiscard]] virtual std::vector<double> final_residuals() const { return {}; }
};

[[nodiscard]] std::unique_ptr<TurbulenceModel> make_turbulence_model(
    const std::string& name, const mesh::Mesh& m, const FluidProperties& fluid,
    const std::vector<TurbulenceBoundarySpec>& boundaries, const TurbulenceSettings& settings = {});
[[nodiscard]] std::vector<std::string> turbulence_model_names();

}  // namespace ember::cfd
