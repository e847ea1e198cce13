// A generic transport equation for a cell scalar (reused later for k, epsilon and T):
//   d(rho_alpha phi)/dt + div(F phi) - div(Gamma grad phi) = S_explicit - S_implicit phi
// with the mass flux F (out of each face's owner), the face diffusivity Gamma and per-volume
// sources given by the caller. Convection scheme and non-orthogonal correction are applied by
// deferred correction (outer iterations re-assemble with the latest gradient).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "cfd/boundary_condition.hpp"
#include "cfd/convection_scheme.hpp"
#include "cfd/fields.hpp"
#include "cfd/gradient.hpp"
#include "cfd/linear_solver.hpp"
#include "mesh/mesh.hpp"

namespace ember::cfd {

struct ScalarTransportSettings {
  std::string convection = "linear_upwind";
  LinearSolverSettings solver{"bicgstab_ilu", 1e-10, 1000};
  double relaxation = 1.0;
  const char* name = "scalar transport";  // of the equation, for messages (a literal)
  bool report_final_residual = false;     // fill last_final_residual() (a matrix product)
};

// Inputs of one assembly; empty spans mean "absent" (no convection, no source, steady).
struct ScalarEquationTerms {
  std::span<const double> mass_flux;        // n_faces
  std::span<const double> diffusivity;      // n_faces
  std::span<const double> source_explicit;  // n_cells, per volume
  std::span<const double> source_implicit;  // n_cells, per volume, >= 0
  std::span<const double> rho_alpha;        // n_cells (transient only)
  std::span<const double> rho_alpha_old;    // n_cells (transient only)
  double time_step = 0.0;                   // 0: steady
  // false: iterate() skips the residual before the solve (a gather over the mesh) for a caller
  // that does not read it, and returns NaN.
  bool residual = true;
};

class ScalarTransport {
 public:
  ScalarTransport(const mesh::Mesh& m, const std::vector<ScalarBoundarySpec>& boundaries,
                  ScalarTransportSettings settings = {});

  [[nodiscard]] CellScalarField& values() { return phi_; }
  [[nodiscard]] const CellScalarField& values() const { return phi_; }
  [[nodiscard]] const CellVectorField& gradient() const { return grad_; }
  [[nodiscard]] std::vector<double> boundary_values() const;
  // Gamma_f |S_f| dphi/dn on every boundary face (n outward, so positive into the domain when
  // the boundary value is the larger), exactly the boundary flux the matrix contains
  // (diffusive_flux with the current conditions and gradient): the wall heat flux / c_f.
  [[nodiscard]] std::vector<double> boundary_diffusive_flux(std::span<const double> gamma) const;
  // phi_old <- phi: the start of an implicit Euler step driven by iterate() (for equations
  // whose outer iterations are interleaved with another solver's, e.g. k-epsilon with SIMPLEC).
  void store_old() { phi_old_ = phi_; }
  // With ScalarTransportSettings::report_final_residual: the normalised residual after the last
  // solve (as iterate()'s return value is before it).
  [[nodiscard]] double last_final_residual() const { return final_residual_; }

  // One assemble-and-solve pass; returns the normalised residual before the solve (NaN when
  // terms.residual is false).
  double iterate(const ScalarEquationTerms& terms);
  // Outer iterations until the residual before a solve is below `tolerance`; returns the count.
  // RunError if `max_iterations` passes do not get there.
  int solve_steady(const ScalarEquationTerms& terms, double tolerance, int max_iterations);
  // Implicit Euler step: phi_old <- phi, then `outer` passes with terms.time_step > 0.
  void advance(const ScalarEquationTerms& terms, int outer);

 private:
  void update_boundary();

  const mesh::Mesh* mesh_;
  ScalarTransportSettings settings_;
  std::vector<std::unique_ptr<ScalarBoundaryCondition>> boundaries_;  // per patch
  std::unique_ptr<ConvectionScheme> scheme_;
  std::unique_ptr<LinearSolver> solver_;
  std::unique_ptr<LeastSquaresGradient> gradient_op_;
  SparsityPattern pattern_;
  SparseMatrix matrix_;
  LinearSystem system_;
  BoundaryCoefficients bc_;
  CellScalarField phi_, phi_old_;
  CellVectorField grad_;
  double final_residual_ = 0.0;
  CellScalarField phi_at_update_;  // phi when the boundary values and gradient were last made
  Vector x_, b_;                   // the solve's unknown and right-hand side, kept between steps
};

// One condition per patch, in patch order; InputError for a missing or unknown patch.
template <class Spec>
std::vector<const Spec*> specs_by_patch(const mesh::Mesh& m, const std::vector<Spec>& specs);

}  // namespace ember::cfd
