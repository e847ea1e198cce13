// A linear system on the mesh in OpenFOAM's lduMatrix layout: one diagonal coefficient per cell,
// one upper and one lower coefficient per internal face, one source per cell. Assembly adds face
// by face without searching; SparsityPattern copies the coefficients into an Eigen matrix whose
// pattern is built once per mesh, for the iterative solvers.
#pragma once

#include <Eigen/Sparse>
#include <span>
#include <vector>

#include "mesh/mesh.hpp"

namespace ember::cfd {

using SparseMatrix = Eigen::SparseMatrix<double>;  // column-major, as Eigen's preconditioners
using Vector = Eigen::VectorXd;

// Row P reads: diag[P] x_P + sum_faces coefficient x_other = source[P].
struct LinearSystem {
  std::vector<double> diag;    // A_PP (n_cells)
  std::vector<double> upper;   // A_PN, row owner(f), column neighbour(f) (n_internal_faces)
  std::vector<double> lower;   // A_NP, row neighbour(f), column owner(f) (n_internal_faces)
  std::vector<double> source;  // b (n_cells)

  LinearSystem() = default;
  explicit LinearSystem(const mesh::Mesh& m)
      : diag(m.n_cells()),
        upper(m.n_internal_faces()),
        lower(m.n_internal_faces()),
        source(m.n_cells()) {}

  void clear();
  // y = A x
  void multiply(const mesh::Mesh& m, std::span<const double> x, std::span<double> y) const;
  // sum_N A_PN x_N per row (the off-diagonal part of A x), the "H" operator's matrix part.
  void multiply_off_diagonal(const mesh::Mesh& m, std::span<const double> x,
                             std::span<double> y) const;
  // The residual |b - A x|_1 normalised as OpenFOAM does (sum |A x - A xbar| + |b - A xbar|,
  // xbar the mean of x), so 1 means "as large as the equation" and the figure is independent
  // of the scaling of the equation.
  [[nodiscard]] double normalised_residual(const mesh::Mesh& m, std::span<const double> x) const;
};

class SparsityPattern {
 public:
  explicit SparsityPattern(const mesh::Mesh& m);
  // A matrix with this pattern (values zero).
  [[nodiscard]] SparseMatrix make_matrix() const { return pattern_; }
  // Copies the coefficients of `system` into `a` (made by make_matrix()).
  void fill(const LinearSystem& system, SparseMatrix& a) const;

 private:
  SparseMatrix pattern_;
  std::vector<int> diag_position_, upper_position_, lower_position_;
};

}  // namespace ember::cfd
