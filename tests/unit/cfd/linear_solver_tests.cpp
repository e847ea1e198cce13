// The linear-solver registry: every solver solves a mesh Poisson problem to its tolerance and
// reports it; a solver that cannot converge says so; an unknown name lists the valid ones.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cfd/boundary_condition.hpp"
#include "cfd/discretisation.hpp"
#include "cfd/linear_solver.hpp"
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
    EXPECT_THAT(
        e.what(),
        HasSubstr("bicgstab_ilu, bicgstab_diagonal, cg_ic, cg_diagonal, direct_ldlt, direct_lu"));
  }
}

}  // namespace
}  // namespace ember::cfd
