// The gas flow: continuity and momentum of the paper (Eqs. 18-19) on the face-addressed mesh,
//   d(alpha rho)/dt + div(alpha rho u) = 0                                         (Eq. 18)
//   d(alpha rho u)/dt + div(alpha rho u u) = -grad p
//       + div(alpha mu_eff (grad u + grad u^T)) + S_explicit - beta u               (Eq. 19)
// with the void fraction alpha a cell field given by the caller (the coupling fills it from
// Eq. 20) and the drag reaction (Eq. 30) as a per-volume source with an explicit part and an
// implicit coefficient beta >= 0, so that stiff drag stays stable. The pressure gradient is
// -grad p, not -alpha grad p, as in the paper's Eq. 19 (DESIGN.md: it goes with the drag
// exponent of Eqs. 24-28 and the buoyancy of Eq. 29).
//
// Pressure-velocity coupling: SIMPLEC (Van Doormaal & Raithby 1984) on collocated variables in
// the form of Moukalled et al. (2016) Sec. 15.7 / OpenFOAM's "consistent" SIMPLE:
//   1. momentum with the old pressure gradient, under-relaxed, gives u*;
//   2. HbyA = (b - sum_N a_N u*_N) / a_P; with rAtU = V / (a_P - sum_N |a_N|) (SIMPLEC) and
//      rAU = V / a_P, HbyA -= (rAU - rAtU) grad p_old;
//   3. Rhie-Chow face flux (Rhie & Chow 1983): phiHbyA_f = alpha_f rho (HbyA)_f . S_f, with
//      Majumdar's (1988) correction for under-relaxation, (1 - lambda_u)(F_prev - rho alpha_f
//      u_prev,f . S), and the time-step consistent correction of Choi (1999) in transient runs;
//   4. pressure: div(alpha_f rho rAtU_f grad p) = div(phiHbyA) + V d(alpha rho)/dt, with
//      non-orthogonal correction; mass flux F = phiHbyA - alpha_f rho rAtU_f (grad p)_f . S_f
//      from the very coefficients of the pressure matrix, so continuity holds to the solver
//      tolerance after every iteration;
//   5. u = HbyA - rAtU grad p.
// Steady runs iterate 1-5 with under-relaxation (a pseudo-time step per cell, Patankar Sec.
// 6.7); transient runs take implicit Euler steps (the paper's scheme) with `outer` SIMPLEC
// iterations each.
//
// Usage (YAML, when the case file grows a gas block; these are the defaults):
//   gas: {convection: linear_upwind, velocity_relaxation: 0.8, pressure_relaxation: 1.0,
//         non_orthogonal_correctors: 1, momentum_solver: {type: bicgstab_ilu, tolerance: 1e-8},
//         pressure_solver: {type: cg_ic, tolerance: 1e-10}}
// mu_eff: a face field, the fluid's viscosity unless a turbulence model (turbulence.hpp) writes
// mu + mu_t into effective_viscosity(), with the wall-function value on wall faces.
// Limitations: constant density, no gravity
// term (pass it in S_explicit), no backflow treatment at pressure outlets, 2D meshes.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "cfd/boundary_condition.hpp"
#include "cfd/convection_scheme.hpp"
#include "cfd/fields.hpp"
#include "cfd/gradient.hpp"
#include "cfd/linear_solver.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

struct FluidProperties {
  double density = 1.0;    // rho [kg/m^3]
  double viscosity = 1.0;  // molecular mu [Pa s]; mu_eff = mu + mu_t per face, see below
};

struct FlowSettings {
  std::string convection = "linear_upwind";
  double velocity_relaxation = 0.8;
  double pressure_relaxation = 1.0;
  int non_orthogonal_correctors = 1;
  LinearSolverSettings momentum_solver{"bicgstab_ilu", 1e-8, 1000};
  LinearSolverSettings pressure_solver{"cg_ic", 1e-10, 4000};
  // Fill the *_final_residual figures of the report (a matrix product per solve; off by
  // default, for benchmarks that compare solver tolerances with other codes).
  bool report_final_residuals = false;
};

struct FlowIterationReport {
  double momentum_residual = 0.0;  // largest normalised residual of the components, before solve
  double pressure_residual = 0.0;  // normalised residual of the first pressure solve
  double continuity_error = 0.0;   // after the iteration, see continuity_error()
  int momentum_iterations = 0;
  int pressure_iterations = 0;
  // With FlowSettings::report_final_residuals: the normalised residuals (as momentum_residual)
  // after the solves, the largest over the components and the pressure solves.
  double momentum_final_residual = 0.0;
  double pressure_final_residual = 0.0;
};

class FlowSolver {
 public:
  FlowSolver(const mesh::Mesh& m, FluidProperties fluid,
             const std::vector<FlowBoundarySpec>& boundaries, FlowSettings settings = {});

  // Fields; set the initial velocity, then call initialise_flux().
  [[nodiscard]] CellVectorField& velocity() { return u_; }
  [[nodiscard]] CellScalarField& pressure() { return p_; }
  [[nodiscard]] CellScalarField& void_fraction() { return alpha_; }
  // Eq. 30 split: per-volume S_explicit [N/m^3] and beta [kg/m^3/s] in S = S_explicit - beta u.
  [[nodiscard]] CellVectorField& momentum_source() { return source_explicit_; }
  [[nodiscard]] CellScalarField& momentum_source_coefficient() { return source_implicit_; }
  [[nodiscard]] const FaceScalarField& mass_flux() const { return flux_; }
  [[nodiscard]] const mesh::Mesh& mesh() const { return *mesh_; }
  [[nodiscard]] const FluidProperties& fluid() const { return fluid_; }
  [[nodiscard]] const CellVectorField& velocity() const { return u_; }
  [[nodiscard]] const CellScalarField& void_fraction() const { return alpha_; }
  [[nodiscard]] const CellScalarField& pressure() const { return p_; }
  // Void fraction at the start of the step being taken (equal to void_fraction() when steady).
  [[nodiscard]] const CellScalarField& void_fraction_old() const { return alpha_old_; }
  // mu_eff on every face [Pa s] (Eq. 19's mu_eff = mu + mu_t); filled with mu at construction.
  [[nodiscard]] FaceScalarField& effective_viscosity() { return mu_eff_; }
  [[nodiscard]] const FaceScalarField& effective_viscosity() const { return mu_eff_; }
  // Velocity on boundary face `face` from its condition and the current cell velocity.
  [[nodiscard]] Vec3 boundary_velocity(int face) const;
  // Least-squares gradients of the velocity components (grad u_k for k < dimension), from the
  // current velocity and its boundary values.
  [[nodiscard]] std::array<CellVectorField, 3> velocity_gradient();
  // The same into existing arrays (resized to n_cells() if they are not).
  void velocity_gradient(std::array<CellVectorField, 3>& grad);
  // Pressure on the boundary faces (n_boundary_faces).
  [[nodiscard]] std::vector<double> boundary_pressure() const;

  // Mass fluxes from the current velocity and void fraction (boundary faces from the
  // conditions); the void fraction now is the one of the start of the first time step.
  void initialise_flux();
  // One SIMPLEC iteration; time_step 0 is steady.
  FlowIterationReport iterate(double time_step = 0.0);
  // Steady iterations until the momentum residual is below `tolerance`; returns the count.
  // RunError if `max_iterations` are not enough.
  int solve_steady(double tolerance, int max_iterations);
  // One implicit Euler step of `time_step` with `outer` SIMPLEC iterations. The void fraction
  // of the previous step is remembered, so the caller sets the new alpha before calling.
  void advance(double time_step, int outer);
  // The start of a step as advance() takes it (old velocity, flux and void fraction), for
  // callers that interleave the iterations with other equations (turbulence).
  void begin_time_step();
  // A resumed run: the mass flux saved with the fields (instead of initialise_flux(), which
  // would recompute it); the void fraction now is the one of the last step.
  void restore_flux(const FaceScalarField& flux);
  // The linear solvers forget their lagged state (LinearSolver::restart): a run calls it when it
  // saves a checkpoint, as a run resumed from that checkpoint starts afresh.
  void restart_solvers() {
    for (MomentumComponent& part : momentum_) part.solver->restart();
    pressure_solver_->restart();
  }

  // sum_c |sum_f F_f + V d(alpha rho)/dt| / (sum_f |F_f| + sum_c |V d(alpha rho)/dt|): the
  // mass imbalance after the last iteration relative to the mass flowing through the faces and
  // accumulating in the cells.
  [[nodiscard]] double continuity_error() const;
  [[nodiscard]] const FlowIterationReport& last_report() const { return report_; }

 private:
  void velocity_boundary(int k);
  void pressure_boundary();

  const mesh::Mesh* mesh_;
  FluidProperties fluid_;
  FlowSettings settings_;
  std::vector<std::unique_ptr<FlowBoundaryCondition>> boundaries_;  // per patch
  bool pressure_fixed_somewhere_ = false;
  std::unique_ptr<ConvectionScheme> scheme_;
  std::unique_ptr<LinearSolver> pressure_solver_;
  std::unique_ptr<LeastSquaresGradient> velocity_gradient_, pressure_gradient_;
  SparsityPattern pattern_;
  SparseMatrix matrix_;
  std::array<BoundaryCoefficients, 3> velocity_bc_;
  BoundaryCoefficients pressure_bc_;

  CellVectorField u_, u_old_;
  // alpha_old_: of the step being taken; alpha_last_step_: at the end of the last one.
  CellScalarField p_, alpha_, alpha_old_, alpha_last_step_;
  CellVectorField source_explicit_;
  CellScalarField source_implicit_;
  FaceScalarField flux_, flux_old_;
  FaceScalarField mu_eff_;
  double time_step_ = 0.0;  // of the last iteration (0: steady)
  FlowIterationReport report_;

  // Work arrays of iterate(), sized once from the mesh, so that an iteration allocates nothing.
  struct Workspace {
    FaceScalarField alpha_f, alpha_old_f, gamma, gamma_p, phi_hbya, pressure_flux, flux_prev;
    CellScalarField rho_alpha, rho_alpha_old, a, sum_off, r_au, r_atu, ddt_coefficient, divergence,
        p_prev;
    std::array<CellScalarField, 3> uk, diag, h;
    std::array<CellVectorField, 3> grad_u;
    CellVectorField grad_p_old, grad_p, grad_p_new, u_prev, hbya;
    LinearSystem system;  // the pressure equation's
    Vector x, b;
    void resize(const mesh::Mesh& m);
  };
  Workspace work_;

  // One velocity component's predictor (step 1 of iterate()) with its own system, matrix,
  // solver and work arrays, so that the components are assembled side by side, one per OpenMP
  // thread, and solved while the pressure matrix is factorised: a component on its own is too
  // small a job to share out loop by loop.
  struct MomentumComponent {
    LinearSystem system;
    SparseMatrix matrix;
    std::unique_ptr<LinearSolver> solver;
    Vector x, b;
    CellScalarField off, s_k, u_old_k;
    FaceScalarField face_term;
    double residual = 0.0, final_residual = 0.0;
    int iterations = 0;
    // Its matrix is component 0's, bit for bit (the same diagonal: the boundary conditions
    // treat the components alike; the off-diagonal coefficients are always the same): solved
    // with component 0's matrix and preconditioner.
    bool matrix_of_first = false;
  };
  void assemble_momentum();                             // all components, and fill their matrices
  void solve_momentum(int k, MomentumComponent& part);  // and H(u*) = b - sum a_N u*_N
  // Steps 2-3 of iterate() after the momentum solves: HbyA, its Rhie-Chow face fluxes and their
  // divergence with the accumulation (the pressure equation's right-hand side).
  void flux_of_hbya(bool transient, double time_step);
  std::array<MomentumComponent, 3> momentum_;
  mutable std::vector<double> balance_;  // of continuity_error()
  CellScalarField velocity_component_;   // of velocity_gradient()
};

}  // namespace ember::cfd
