#include "cfd/linear_solver.hpp"

#include <fmt/format.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseLU>
#include <array>
#include <type_traits>

#include "core/error.hpp"

namespace ember::cfd {
namespace {

template <class EigenSolver>
class EigenIterativeSolver final : public LinearSolver {
 public:
  explicit EigenIterativeSolver(const LinearSolverSettings& s) : settings_(s) {}

  SolveReport solve(const SparseMatrix& a, const Vector& b, Vector& x,
                    std::string_view what) override {
    solver_.setTolerance(settings_.tolerance);
    solver_.setMaxIterations(settings_.max_iterations);
    if constexpr (std::is_same_v<typename EigenSolver::Preconditioner,
                                 Eigen::IncompleteLUT<double>>) {
      // Eigen's defaults (drop tolerance 1e-12, fill factor 10) make a nearly complete LU that
      // costs more than the solve; a sparse ILU with little fill is the usual smoother choice.
      solver_.preconditioner().setDroptol(1e-3);
      solver_.preconditioner().setFillfactor(2);
    }
    solver_.compute(a);
    if (solver_.info() != Eigen::Success) {
      throw RunError(
          fmt::format("cfd: the {} preconditioner could not be built for the {} "
                      "equation (matrix not suitable for it)",
                      settings_.type, what));
    }
    Vector guess = x;
    x = solver_.solveWithGuess(b, guess);
    SolveReport report{static_cast<int>(solver_.iterations()), solver_.error()};
    if (solver_.info() != Eigen::Success || !std::isfinite(report.residual)) {
      throw RunError(fmt::format(
          "cfd: the {} solver did not converge on the {} equation: relative residual {:.3e} "
          "after {} iterations (tolerance {:.1e}, at most {} iterations)",
          settings_.type, what, report.residual, report.iterations, settings_.tolerance,
          settings_.max_iterations));
    }
    return report;
  }

 private:
  LinearSolverSettings settings_;
  EigenSolver solver_;
};

// Sparse direct factorisation. The fill-reducing ordering and symbolic analysis are done once
// (the pattern of a mesh's matrices never changes), the numeric factorisation every solve: for
// 2D meshes of some ten thousand cells this is cheaper than a Krylov solve to 1e-10.
template <class EigenSolver>
class EigenDirectSolver final : public LinearSolver {
 public:
  explicit EigenDirectSolver(const LinearSolverSettings& s) : settings_(s) {}

  SolveReport solve(const SparseMatrix& a, const Vector& b, Vector& x,
                    std::string_view what) override {
    if (!analysed_ || a.nonZeros() != non_zeros_) {
      solver_.analyzePattern(a);
      analysed_ = true;
      non_zeros_ = a.nonZeros();
    }
    solver_.factorize(a);
    if (solver_.info() != Eigen::Success) {
      throw RunError(
          fmt::format("cfd: the {} factorisation failed on the {} equation (singular "
                      "matrix?)",
                      settings_.type, what));
    }
    x = solver_.solve(b);
    const double b_norm = b.norm();
    const double residual = b_norm > 0.0 ? (b - a * x).norm() / b_norm : 0.0;
    if (!(residual <= settings_.tolerance)) {
      throw RunError(
          fmt::format("cfd: the {} solver did not converge on the {} equation: "
                      "relative residual {:.3e} after 1 iterations (tolerance {:.1e})",
                      settings_.type, what, residual, settings_.tolerance));
    }
    return {1, residual};
  }

 private:
  LinearSolverSettings settings_;
  EigenSolver solver_;
  bool analysed_ = false;
  Eigen::Index non_zeros_ = 0;
};

template <class EigenSolver>
std::unique_ptr<LinearSolver> make(const LinearSolverSettings& s) {
  return std::make_unique<EigenIterativeSolver<EigenSolver>>(s);
}

template <class EigenSolver>
std::unique_ptr<LinearSolver> make_direct(const LinearSolverSettings& s) {
  return std::make_unique<EigenDirectSolver<EigenSolver>>(s);
}

using Ilu = Eigen::IncompleteLUT<double>;
using Ic = Eigen::IncompleteCholesky<double>;
using Jacobi = Eigen::DiagonalPreconditioner<double>;
constexpr int kFull = Eigen::Lower | Eigen::Upper;

struct Entry {
  std::string_view name;
  std::unique_ptr<LinearSolver> (*make)(const LinearSolverSettings&);
};

// The registry: one line per solver.
const std::array<Entry, 6> kSolvers{{
    {"bicgstab_ilu", make<Eigen::BiCGSTAB<SparseMatrix, Ilu>>},
    {"bicgstab_diagonal", make<Eigen::BiCGSTAB<SparseMatrix, Jacobi>>},
    {"cg_ic", make<Eigen::ConjugateGradient<SparseMatrix, kFull, Ic>>},
    {"cg_diagonal", make<Eigen::ConjugateGradient<SparseMatrix, kFull, Jacobi>>},
    {"direct_ldlt", make_direct<Eigen::SimplicialLDLT<SparseMatrix>>},
    {"direct_lu", make_direct<Eigen::SparseLU<SparseMatrix>>},
}};

}  // namespace

std::vector<std::string> linear_solver_names() {
  std::vector<std::string> names;
  for (const auto& e : kSolvers) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<LinearSolver> make_linear_solver(const LinearSolverSettings& s) {
  for (const auto& e : kSolvers) {
    if (e.name == s.type) return e.make(s);
  }
  throw InputError(fmt::format("cfd: unknown linear solver '{}'; valid: {}", s.type,
                               fmt::join(linear_solver_names(), ", ")));
}

}  // namespace ember::cfd
