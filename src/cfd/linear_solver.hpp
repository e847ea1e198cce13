// Linear solvers behind one small interface: Eigen's sparse Krylov solvers with a
// preconditioner. Chosen by name from an explicit table (linear_solver.cpp):
//   bicgstab_ilu       BiCGSTAB + incomplete LU with threshold (momentum, scalars; non-symmetric)
//   bicgstab_diagonal  BiCGSTAB + Jacobi
//   bicgstab_dilu      BiCGSTAB + diagonal incomplete LU (OpenFOAM's DILU; dilu_preconditioner.hpp)
//   cg_ic              conjugate gradient + incomplete Cholesky (pressure; symmetric positive)
//   cg_diagonal        conjugate gradient + Jacobi
//   direct_ldlt        sparse Cholesky (LDL^T, AMD ordering; symmetric matrices: pressure)
//   direct_lu          sparse LU (COLAMD ordering; any matrix)
//   cg_lagged_cholesky conjugate gradient preconditioned by the LDL^T factors of an earlier
//                      matrix, renewed when CG slows down (transient pressure; symmetric)
// Usage (case file, docs/case-file.md):
//   gas: {pressure_solver: direct_ldlt, pressure_tolerance: 1.0e-8,
//         momentum_solver: bicgstab_diagonal, momentum_tolerance: 1.0e-8}
// The tolerance is relative: |b - A x|_2 <= tolerance |b|_2 (Eigen's criterion; the direct
// solvers check it too and report one iteration).
// Limitations: no algebraic multigrid yet (the interface leaves room for one).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cfd/linear_system.hpp"

namespace ember::cfd {

struct LinearSolverSettings {
  std::string type = "bicgstab_ilu";
  double tolerance = 1e-8;
  int max_iterations = 1000;
};

struct SolveReport {
  int iterations = 0;
  double residual = 0.0;  // relative, |b - A x| / |b|
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Solves a x = b starting from x. RunError naming `what`, the iterations and the residual
  // reached if it does not converge (or the preconditioner cannot be built).
  virtual SolveReport solve(const SparseMatrix& a, const Vector& b, Vector& x,
                            std::string_view what) = 0;
  // solve() for another right-hand side of the matrix of the last solve() on this solver, `a`
  // unchanged since (the caller vouches): the preconditioner is not built again. The velocity
  // components share their matrix when their boundary conditions treat them alike.
  virtual SolveReport solve_same_matrix(const SparseMatrix& a, const Vector& b, Vector& x,
                                        std::string_view what) {
    return solve(a, b, x, what);
  }
  // Work on `a` alone, ahead of solve() with the same matrix: the direct solvers' factorisation
  // (and cg_lagged_cholesky's when its factors are due), so that a caller can run it on one
  // thread while another assembles the right-hand side. Optional: solve() does it if needed.
  virtual void prepare(const SparseMatrix& a, std::string_view what) {
    static_cast<void>(a);
    static_cast<void>(what);
  }
  // Forget what earlier solves left behind (cg_lagged_cholesky's factors), so that a run that
  // saves a checkpoint and a run resumed from it take the same path from there.
  virtual void restart() {}
};

// InputError listing linear_solver_names() for an unknown type.
[[nodiscard]] std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings& s);
[[nodiscard]] std::vector<std::string> linear_solver_names();

}  // namespace ember::cfd
