// The linear-solver registry: every solver solves a mesh Poisson problem to its tolerance and
// reports it; a solver that cannot converge says so; an unknown name lists the valid ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <string>

#include "cfd/boundary_condition.hpp"
#include "cfd/dilu_preconditioner.hpp"
#include "cfd/discretisation.hpp"
#include "cfd/linear_solver.hpp"
#include "cfd/sparse_ldlt.hpp"
#include "cfd_unit_util.hpp"
#include "core/error.hpp"

namespace ember::cfd {
namespace {

using ::testing::HasSubstr;

// -lap phi = 1 with phi = 0 on the boundary: symmetric positive definite.
LinearSystem poisson(const mesh::Mesh& m) {
  LinearSystem sys(m);
  BoundaryCoefficients bc(m);
  for (int f = m.n_internal_faces(); f < m.n_faces(); ++f) {
    bc.set_fixed_value(f - m.n_internal_faces(), boundary_delta(m, f), 0.0);
  }
  const std::vector<double> gamma(m.n_faces(), 1.0);
  add_diffusion(m, gamma, bc, {}, sys);
  const std::vector<double> one(m.n_cells(), 1.0);
  add_source(m, one, {}, sys);
  return sys;
}

TEST(LinearSolver, EveryRegisteredSolverReachesItsTolerance) {
  const mesh::Mesh m = testing::distorted_mesh(16);
  const LinearSystem sys = poisson(m);
  SparsityPattern pattern(m);
  SparseMatrix a = pattern.make_matrix();
  pattern.fill(sys, a);
  const Vector b = Eigen::Map<const Vector>(sys.source.data(), m.n_cells());
  for (const std::string& name : linear_solver_names()) {
    auto solver = make_linear_solver({name, 1e-10, 1000});
    Vector x = Vector::Zero(m.n_cells());
    const SolveReport r = solver->solve(a, b, x, "test");
    EXPECT_GT(r.iterations, 0) << name;
    EXPECT_LE(r.residual, 1e-10) << name;
    EXPECT_LE((b - a * x).norm(), 1.01e-10 * b.norm()) << name;
  }
}

TEST(LinearSolver, NonConvergenceIsARunErrorWithTheFigures) {
  const mesh::Mesh m = testing::distorted_mesh(16);
  const LinearSystem sys = poisson(m);
  SparsityPattern pattern(m);
  SparseMatrix a = pattern.make_matrix();
  pattern.fill(sys, a);
  const Vector b = Eigen::Map<const Vector>(sys.source.data(), m.n_cells());
  auto solver = make_linear_solver({"cg_diagonal", 1e-12, 2});
  Vector x = Vector::Zero(m.n_cells());
  try {
    solver->solve(a, b, x, "pressure");
    FAIL() << "expected a RunError";
  } catch (const RunError& e) {
    EXPECT_THAT(e.what(), HasSubstr("did not converge on the pressure equation"));
    EXPECT_THAT(e.what(), HasSubstr("after 2 iterations"));
  }
}

TEST(LinearSolver, UnknownNameListsTheValidOnes) {
  try {
    (void)make_linear_solver({"gamg", 1e-8, 10});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown linear solver 'gamg'"));
    EXPECT_THAT(e.what(),
                HasSubstr("bicgstab_ilu, bicgstab_diagonal, bicgstab_dilu, cg_ic, cg_diagonal, "
                          "direct_ldlt, direct_lu"));
  }
}

// Implicit-Euler, upwind convection-diffusion on an n x n grid of unit cells (five-point, no
// flux through the sides): diagonal dt^-1 + sum of the neighbours' couplings, a swirling flow
// of cell Peclet number `peclet` so that the matrix is far from symmetric.
SparseMatrix convection_diffusion(int n, double peclet, double inverse_dt) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = (j + 0.5) / n - 0.5, y = (i + 0.5) / n - 0.5;
      const double ux = -peclet * y * 2, uy = peclet * x * 2;  // rotation, |u| <= peclet
      double diag = inverse_dt;
      const auto couple = [&](int ii, int jj, double outflow) {
        if (ii < 0 || ii >= n || jj < 0 || jj >= n) return;
        const double a = 1.0 + std::max(-outflow, 0.0);  // diffusion + upwind inflow
        t.emplace_back(id(i, j), id(ii, jj), -a);
        diag += 1.0 + std::max(outflow, 0.0);
      };
      couple(i, j + 1, ux);
      couple(i, j - 1, -ux);
      couple(i + 1, j, uy);
      couple(i - 1, j, -uy);
      t.emplace_back(id(i, j), id(i, j), diag);
    }
  }
  SparseMatrix a(n * n, n * n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  return a;
}

// The preconditioners that keep what they learnt of the pattern (DILU's diagonal and transpose
// positions) must take a second matrix of the same pattern, with other values far from
// symmetric, as itself: each solve reaches the tolerance on the matrix it was given.
TEST(LinearSolver, KrylovSolversTakeEachNewMatrixOfTheSamePattern) {
  const SparseMatrix first = convection_diffusion(30, 5.0, 0.5);
  const SparseMatrix second = convection_diffusion(30, 1.0, 2.0);
  const Vector b = Vector::LinSpaced(first.rows(), 1.0, 2.0);
  for (const char* name : {"bicgstab_diagonal", "bicgstab_dilu", "bicgstab_ilu"}) {
    auto solver = make_linear_solver({name, 1e-10, 1000});
    for (const SparseMatrix* a : {&first, &second, &first}) {
      Vector x = Vector::Zero(a->rows());
      solver->solve(*a, b, x, "test");
      EXPECT_LE((b - *a * x).norm(), 1.01e-10 * b.norm()) << name;
    }
  }
}

// A second right-hand side of the last matrix (the velocity components' shared matrix): the
// same bits as a solver that builds its preconditioner afresh, for every registered solver; a
// matrix other than the last one is taken as new.
TEST(LinearSolver, SolveSameMatrixIsASolveWithTheKeptPreconditioner) {
  const SparseMatrix first = convection_diffusion(30, 5.0, 0.5);
  const SparseMatrix second = convection_diffusion(30, 1.0, 2.0);
  const Vector b1 = Vector::LinSpaced(first.rows(), 1.0, 2.0);
  const Vector b2 = Vector::LinSpaced(first.rows(), -3.0, 1.0);
  for (const std::string& name : linear_solver_names()) {
    if (name == "cg_ic" || name == "cg_diagonal" || name == "direct_ldlt" ||
        name == "cg_lagged_cholesky") {
      continue;  // for symmetric matrices; convection_diffusion is not
    }
    auto kept = make_linear_solver({name, 1e-10, 1000});
    Vector x1 = Vector::Zero(first.rows());
    kept->solve(first, b1, x1, "test");
    Vector x2 = Vector::Zero(first.rows());
    kept->solve_same_matrix(first, b2, x2, "test");
    Vector fresh_x2 = Vector::Zero(first.rows());
    make_linear_solver({name, 1e-10, 1000})->solve(first, b2, fresh_x2, "test");
    EXPECT_TRUE(x2 == fresh_x2) << name;
    Vector y = Vector::Zero(second.rows());
    kept->solve_same_matrix(second, b2, y, "test");  // not the last matrix: built anew
    EXPECT_LE((b2 - second * y).norm(), 1.01e-10 * b2.norm()) << name;
  }
}

// direct_ldlt permutes the matrix through a map made once per pattern instead of Eigen's twist
// at every factorisation: its solutions are Eigen's SimplicialLDLT's (AMD ordering) to the bit,
// for two matrices of one pattern with other values (the second, where a stale map would show,
// a Poisson problem with diffusivities varying by a factor of 5), solved in turn.
TEST(LinearSolver, DirectLdltIsEigensSimplicialLdltToTheBit) {
  const mesh::Mesh m = testing::distorted_mesh(16);
  SparsityPattern pattern(m);
  const Vector b = Vector::LinSpaced(m.n_cells(), 1.0, 3.0);
  SparseMatrix first = pattern.make_matrix(), second = pattern.make_matrix();
  pattern.fill(poisson(m), first);
  {
    LinearSystem sys(m);
    BoundaryCoefficients bc(m);
    for (int f = m.n_internal_faces(); f < m.n_faces(); ++f) {
      bc.set_fixed_value(f - m.n_internal_faces(), boundary_delta(m, f), 0.0);
    }
    std::vector<double> gamma(m.n_faces());
    for (int f = 0; f < m.n_faces(); ++f) gamma[f] = 1.0 + 4.0 * std::abs(std::sin(0.37 * f));
    add_diffusion(m, gamma, bc, {}, sys);
    pattern.fill(sys, second);
  }
  auto solver = make_linear_solver({"direct_ldlt", 1e-10, 1});
  for (const SparseMatrix* a : {&first, &second, &first}) {
    Eigen::SimplicialLDLT<SparseMatrix> eigen(*a);
    ASSERT_EQ(eigen.info(), Eigen::Success);
    const Vector expected = eigen.solve(b);
    Vector x = Vector::Zero(m.n_cells());
    solver->solve(*a, b, x, "test");
    EXPECT_EQ((x - expected).cwiseAbs().maxCoeff(), 0.0);
  }
}

// SparseLdlt's factors are Eigen's SimplicialLDLT's to the bit (the same ordering, the same
// arithmetic in the same order: sparse_ldlt.hpp), and a panel of three right-hand sides solved
// at once gives each one's solution alone, to the bit.
TEST(SparseLdlt, FactorsAreEigensAndAPanelSolvesEachFieldAsAlone) {
  const mesh::Mesh m = testing::distorted_mesh(12);
  SparsityPattern pattern(m);
  SparseMatrix a = pattern.make_matrix();
  pattern.fill(poisson(m), a);
  SparseLdlt ldlt;
  ldlt.analyse(a);
  ASSERT_TRUE(ldlt.factorize(a));
  Eigen::SimplicialLDLT<SparseMatrix> eigen(a);
  ASSERT_EQ(eigen.info(), Eigen::Success);
  const int n = m.n_cells();
  std::vector<Vector> b;
  for (int f = 0; f < 3; ++f) b.push_back(Vector::LinSpaced(n, 1.0 + f, -2.0 * f));
  std::vector<double> panel(static_cast<std::size_t>(3 * n));
  for (int f = 0; f < 3; ++f) {
    const Vector expected = eigen.solve(b[f]);
    Vector x(n);
    ldlt.solve({b[f].data(), static_cast<std::size_t>(n)}, {x.data(), static_cast<std::size_t>(n)});
    EXPECT_EQ((x - expected).cwiseAbs().maxCoeff(), 0.0) << "field " << f;
    for (int c = 0; c < n; ++c) panel[3 * ldlt.factor_row(c) + f] = b[f][c];
  }
  ldlt.solve_panel(panel, 3);
  for (int f = 0; f < 3; ++f) {
    const Vector expected = eigen.solve(b[f]);
    for (int c = 0; c < n; ++c) {
      ASSERT_EQ(panel[3 * ldlt.factor_row(c) + f], expected[c]) << "field " << f << " cell " << c;
    }
  }
}

// A zero pivot is reported, not divided by, and the factorisation after it starts clean: the
// Neumann Laplacian (rows summing to zero) is singular, its last pivot zero in exact arithmetic;
// a matrix of another pattern is an error naming both sizes.
TEST(SparseLdlt, ReportsAZeroPivotAndRefusesAnotherPattern) {
  SparseMatrix singular(2, 2), regular(2, 2);
  singular.insert(0, 0) = 1.0;
  singular.insert(1, 0) = -1.0;
  singular.insert(0, 1) = -1.0;
  singular.insert(1, 1) = 1.0;
  singular.makeCompressed();
  regular = singular;
  regular.coeffRef(1, 1) = 3.0;  // pivots 1 and 2
  SparseLdlt ldlt;
  ldlt.analyse(singular);
  EXPECT_FALSE(ldlt.factorize(singular));
  ASSERT_TRUE(ldlt.factorize(regular));
  const std::array<double, 2> b{1.0, 0.0};
  std::array<double, 2> x{};
  ldlt.solve(b, x);  // [1 -1; -1 3] x = (1, 0): x = (1.5, 0.5)
  EXPECT_DOUBLE_EQ(x[0], 1.5);
  EXPECT_DOUBLE_EQ(x[1], 0.5);
  const mesh::Mesh m = testing::distorted_mesh(4);
  SparsityPattern pattern(m);
  SparseMatrix other = pattern.make_matrix();
  pattern.fill(poisson(m), other);
  EXPECT_THAT([&] { static_cast<void>(ldlt.factorize(other)); },
              ::testing::ThrowsMessage<Error>(HasSubstr("the pattern analysed has 2 rows")));
}

// A tridiagonal matrix's graph has no triangles, so its LU has no fill and DILU is exact
// (Pommerell 1992): M^-1 A x = x to round-off, for a non-symmetric matrix.
TEST(DiluPreconditioner, IsTheExactFactorisationOfATridiagonalMatrix) {
  const int n = 60;
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 3.0 + 0.01 * i);
    if (i > 0) t.emplace_back(i, i - 1, -1.5);
    if (i + 1 < n) t.emplace_back(i, i + 1, -0.4 - 0.001 * i);
  }
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  a.makeCompressed();
  DiluPreconditioner m(a);
  ASSERT_EQ(m.info(), Eigen::Success);
  const Vector x = Vector::LinSpaced(n, -1.0, 2.0);
  const Vector ax = a * x;
  Vector y(n);
  y = m.solve(ax);
  EXPECT_LE((y - x).norm(), 1e-13 * x.norm());
}

// On a five-point matrix DILU keeps its diagonal as A's (M_ii = a_ii, by construction of d*),
// and it cuts BiCGSTAB's iterations against Jacobi, as it does in OpenFOAM's PBiCGStab.
TEST(DiluPreconditioner, KeepsTheDiagonalAndCutsBicgstabIterations) {
  const int small = 10;
  const SparseMatrix a_small = convection_diffusion(small, 5.0, 0.5);
  DiluPreconditioner m(a_small);
  ASSERT_EQ(m.info(), Eigen::Success);
  // M e_k's k-th entry is a_kk: M = (D* + L) D*^-1 (D* + U) has diagonal d*_k + sum l u / d*.
  const Eigen::MatrixXd dense_a(a_small);
  const int cells = small * small;
  Eigen::MatrixXd dense_m_inverse(cells, cells);
  Vector e = Vector::Zero(cells), col(cells);
  for (int k = 0; k < cells; ++k) {
    e[k] = 1.0;
    col = m.solve(e);
    dense_m_inverse.col(k) = col;
    e[k] = 0.0;
  }
  const Eigen::MatrixXd dense_m =
      dense_m_inverse.partialPivLu().solve(Eigen::MatrixXd::Identity(cells, cells));
  EXPECT_LE((dense_m.diagonal() - dense_a.diagonal()).cwiseAbs().maxCoeff(),
            1e-10 * dense_a.diagonal().cwiseAbs().maxCoeff());

  const int n = 40;
  const SparseMatrix a = convection_diffusion(n, 5.0, 0.5);
  const Vector b = Vector::Ones(n * n);
  const auto iterations = [&](const std::string& name) {
    auto solver = make_linear_solver({name, 1e-10, 1000});
    Vector x = Vector::Zero(n * n);
    const SolveReport r = solver->solve(a, b, x, "test");
    EXPECT_LE((b - a * x).norm(), 1.01e-10 * b.norm()) << name;
    return r.iterations;
  };
  const int jacobi = iterations("bicgstab_diagonal");
  const int dilu = iterations("bicgstab_dilu");
  EXPECT_LT(2 * dilu, jacobi) << "DILU " << dilu << ", Jacobi " << jacobi;
}

}  // namespace
}  // namespace ember::cfd
