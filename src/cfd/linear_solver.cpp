#include "cfd/linear_solver.hpp"

#include <fmt/format.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <span>
#include <type_traits>

#include "cfd/dilu_preconditioner.hpp"
#include "cfd/sparse_ldlt.hpp"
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
    prepared_ = nullptr;
    solver_.compute(a);
    if (solver_.info() != Eigen::Success) {
      throw RunError(
          fmt::format("cfd: the {} preconditioner could not be built for the {} "
                      "equation (matrix not suitable for it)",
                      settings_.type, what));
    }
    prepared_ = &a;
    return solve_prepared(b, x, what);
  }

  SolveReport solve_same_matrix(const SparseMatrix& a, const Vector& b, Vector& x,
                                std::string_view what) override {
    if (prepared_ != &a) return solve(a, b, x, what);
    return solve_prepared(b, x, what);
  }

 private:
  SolveReport solve_prepared(const Vector& b, Vector& x, std::string_view what) {
    solver_._solve_with_guess_impl(b, x);  // in place from the guess x (no copies)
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

  LinearSolverSettings settings_;
  EigenSolver solver_;
  const SparseMatrix* prepared_ = nullptr;  // the matrix the preconditioner is of
};

// SparseLdlt (Eigen's SimplicialLDLT to the bit, its pattern work done once: sparse_ldlt.hpp)
// with the interface of Eigen's direct solvers that EigenDirectSolver uses.
class LdltFactors {
 public:
  void analyzePattern(const SparseMatrix& a) { ldlt_.analyse(a); }
  void factorize(const SparseMatrix& a) { ok_ = ldlt_.factorize(a); }
  [[nodiscard]] Eigen::ComputationInfo info() const {
    return ok_ ? Eigen::Success : Eigen::NumericalIssue;
  }
  void solve_into(const Vector& b, Vector& x) { ldlt_.solve(b, x); }

 private:
  SparseLdlt ldlt_;
  bool ok_ = false;
};

// Sparse direct factorisation. The fill-reducing ordering and symbolic analysis are done once
// (the pattern of a mesh's matrices never changes), the numeric factorisation every solve: for
// 2D meshes of some ten thousand cells this is cheaper than a Krylov solve to 1e-10.
template <class EigenSolver>
class EigenDirectSolver final : public LinearSolver {
 public:
  explicit EigenDirectSolver(const LinearSolverSettings& s) : settings_(s) {}

  void prepare(const SparseMatrix& a, std::string_view what) override {
    if (!analysed_ || a.nonZeros() != non_zeros_) {
      solver_.analyzePattern(a);
      analysed_ = true;
      non_zeros_ = a.nonZeros();
      factored_.clear();
    }
    // The same matrix again (prepared ahead, or the non-orthogonal correctors of one pressure
    // equation): keep the factors. The comparison is exact, so the result is the same as
    // refactorising.
    const std::span<const double> values(a.valuePtr(), static_cast<std::size_t>(a.nonZeros()));
    if (!std::equal(values.begin(), values.end(), factored_.begin(), factored_.end())) {
      solver_.factorize(a);
      factored_.assign(values.begin(), values.end());
    }
    if (solver_.info() != Eigen::Success) {
      factored_.clear();
      throw RunError(
          fmt::format("cfd: the {} factorisation failed on the {} equation (singular "
                      "matrix?)",
                      settings_.type, what));
    }
  }

  SolveReport solve(const SparseMatrix& a, const Vector& b, Vector& x,
                    std::string_view what) override {
    prepare(a, what);
    if constexpr (requires { solver_.solve_into(b, x); }) {
      solver_.solve_into(b, x);  // without a temporary
    } else {
      x = solver_.solve(b);
    }
    const double b_norm = b.norm();
    residual_ = b;
    residual_.noalias() -= a * x;
    const double residual = b_norm > 0.0 ? residual_.norm() / b_norm : 0.0;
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
  std::vector<double> factored_;  // values of the matrix the factors are of
  Vector residual_;               // b - A x (work space)
};

// Conjugate gradients preconditioned by the sparse Cholesky factors (LDL^T, AMD ordering) of an
// earlier matrix of the same pattern. The pressure matrix of a transient run changes little from
// one step to the next (its coefficients are alpha_f rho rAtU_f, and rAtU is close to dt / rho
// when dt is small), so the factors of an earlier step make CG converge in one to three
// iterations, each a pair of triangular solves: cheaper than a new factorisation. The factors
// are renewed when a solve needed more than kRefreshIterations, or failed to converge in
// kMaxLaggedIterations (then at once, and CG goes on with the new factors). Deterministic: the
// refresh depends only on the iteration counts. Symmetric positive (semi-)definite matrices.
class LaggedCholeskyCg final : public LinearSolver {
 public:
  explicit LaggedCholeskyCg(const LinearSolverSettings& s) : settings_(s) {}

  void prepare(const SparseMatrix& a, std::string_view what) override {
    if (!factors_.analysed_for(a)) {
      factors_.analyse(a);
      stale_ = true;
    }
    if (stale_) refactor(a, what);
  }

  SolveReport solve(const SparseMatrix& a, const Vector& b, Vector& x,
                    std::string_view what) override {
    prepare(a, what);
    const double b_norm = b.norm();
    if (b_norm == 0.0) {
      x.setZero();
      return {0, 0.0};
    }
    const double target = settings_.tolerance * b_norm;
    r_.noalias() = b - a * x;
    double r_norm = r_.norm();
    int iterations = 0;
    int since_refresh = 0;
    while (r_norm > target) {
      if (iterations >= settings_.max_iterations) {
        throw RunError(fmt::format(
            "cfd: the {} solver did not converge on the {} equation: relative residual {:.3e} "
            "after {} iterations (tolerance {:.1e})",
            settings_.type, what, r_norm / b_norm, iterations, settings_.tolerance));
      }
      if (since_refresh == kMaxLaggedIterations) {
        // The factors are too far from this matrix: new ones, and CG restarts from x.
        refactor(a, what);
        since_refresh = 0;
      }
      if (since_refresh == 0) {
        factors_.solve(r_, z_);
        p_ = z_;
        rz_ = r_.dot(z_);
      }
      q_.noalias() = a * p_;
      const double step = rz_ / p_.dot(q_);
      x += step * p_;
      r_ -= step * q_;
      r_norm = r_.norm();
      ++iterations;
      ++since_refresh;
      if (r_norm <= target) break;
      factors_.solve(r_, z_);
      const double rz_new = r_.dot(z_);
      p_ = z_ + (rz_new / rz_) * p_;
      rz_ = rz_new;
    }
    if (!std::isfinite(r_norm)) {
      throw RunError(
          fmt::format("cfd: the {} solver diverged on the {} equation", settings_.type, what));
    }
    stale_ = iterations > kRefreshIterations;
    return {iterations, r_norm / b_norm};
  }

  void restart() override { stale_ = true; }

 private:
  static constexpr int kRefreshIterations = 3;
  static constexpr int kMaxLaggedIterations = 8;

  void refactor(const SparseMatrix& a, std::string_view what) {
    if (!factors_.factorize(a)) {
      throw RunError(
          fmt::format("cfd: the {} factorisation failed on the {} equation (matrix not positive?)",
                      settings_.type, what));
    }
    stale_ = false;
  }

  LinearSolverSettings settings_;
  SparseLdlt factors_;
  bool stale_ = true;
  Vector r_, z_, p_, q_;
  double rz_ = 0.0;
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
const std::array<Entry, 8> kSolvers{{
    {"bicgstab_ilu", make<Eigen::BiCGSTAB<SparseMatrix, Ilu>>},
    {"bicgstab_diagonal", make<Eigen::BiCGSTAB<SparseMatrix, Jacobi>>},
    {"bicgstab_dilu", make<Eigen::BiCGSTAB<SparseMatrix, DiluPreconditioner>>},
    {"cg_ic", make<Eigen::ConjugateGradient<SparseMatrix, kFull, Ic>>},
    {"cg_diagonal", make<Eigen::ConjugateGradient<SparseMatrix, kFull, Jacobi>>},
    {"direct_ldlt", make_direct<LdltFactors>},
    {"direct_lu", make_direct<Eigen::SparseLU<SparseMatrix>>},
    {"cg_lagged_cholesky",
     [](const LinearSolverSettings& s) -> std::unique_ptr<LinearSolver> {
       return std::make_unique<LaggedCholeskyCg>(s);
     }},
}};

}  // namespace

std::vector<std::string> linear_solver_names() {
  std::vector<std::string> names;
  names.reserve(kSolvers.size());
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
