#include "coupling/smoothing.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "cfd/boundary_condition.hpp"
#include "cfd/discretisation.hpp"
#include "core/error.hpp"

namespace ember::coupling {

CellSmoothing::CellSmoothing(const mesh::Mesh& mesh, double sigma) : mesh_(mesh) {
  if (!(sigma > 0) || !std::isfinite(sigma)) {
    throw Error(fmt::format("smoothing: the kernel width must be positive, got {}", sigma));
  }
  // (V - L^2 lap) with L^2 = sigma^2 / 2 and no flux through the boundary.
  const double l2 = 0.5 * sigma * sigma;
  cfd::BoundaryCoefficients no_flux(mesh);
  for (int f = mesh.n_internal_faces(); f < mesh.n_faces(); ++f) {
    no_flux.set_fixed_gradient(f - mesh.n_internal_faces(), cfd::boundary_delta(mesh, f), 0.0);
  }
  cfd::LinearSystem system(mesh);
  const std::vector<double> gamma(static_cast<std::size_t>(mesh.n_faces()), l2);
  cfd::add_diffusion(mesh, gamma, no_flux, {}, system);
  for (int c = 0; c < mesh.n_cells(); ++c) system.diag[c] += mesh.cell_volumes[c];
  const cfd::SparsityPattern pattern(mesh);
  cfd::SparseMatrix a = pattern.make_matrix();
  pattern.fill(system, a);
  const Eigen::SimplicialLDLT<cfd::SparseMatrix> factors(a);
  if (factors.info() != Eigen::Success) {
    throw Error("smoothing: the factorisation of the smoothing matrix failed");
  }
  // The factors as plain arrays (the solve below is Eigen's, several fields at a time).
  const auto& l = factors.matrixL().nestedExpression();  // unit lower: no diagonal stored
  const auto n = static_cast<int>(l.cols());
  column_start_.assign(1, 0);
  for (int i = 0; i < n; ++i) {
    for (cfd::SparseMatrix::InnerIterator it(l, i); it; ++it) {
      if (it.index() <= i) continue;  // the solve's own skip of a stored diagonal
      row_.push_back(static_cast<int>(it.index()));
      value_.push_back(it.value());
    }
    column_start_.push_back(static_cast<int>(row_.size()));
  }
  const Eigen::VectorXd d = factors.vectorD();
  inverse_diagonal_.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) inverse_diagonal_[i] = 1.0 / d[i];  // Eigen's D^-1, as products
  // Eigen's P b puts b[c] in row P[c].
  const auto& p = factors.permutationP().indices();
  permuted_row_.resize(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) permuted_row_[c] = p.size() > 0 ? p[c] : c;
}

template <int Fields>
void CellSmoothing::solve(std::span<const std::span<double>> fields, Work& w) const {
  const auto n = static_cast<std::size_t>(mesh_.n_cells());
  w.panel.resize(n * Fields);
  double* y = w.panel.data();
  for (std::size_t c = 0; c < n; ++c) {
    const auto r = static_cast<std::size_t>(permuted_row_[c]) * Fields;
    for (int f = 0; f < Fields; ++f) y[r + f] = mesh_.cell_volumes[c] * fields[f][c];
  }
  // L y = b by columns, skipping a zero as Eigen's sparse triangular solve does.
  for (std::size_t i = 0; i < n; ++i) {
    std::array<double, Fields> t;
    for (int f = 0; f < Fields; ++f) t[f] = y[i * Fields + f];
    for (int k = column_start_[i]; k < column_start_[i + 1]; ++k) {
      double* yr = y + static_cast<std::size_t>(row_[k]) * Fields;
      const double v = value_[k];
      for (int f = 0; f < Fields; ++f) {
        if (t[f] != 0) yr[f] -= t[f] * v;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int f = 0; f < Fields; ++f) y[i * Fields + f] = inverse_diagonal_[i] * y[i * Fields + f];
  }
  // L^T y = z by rows of L^T (columns of L), from the last.
  for (std::size_t i = n; i-- > 0;) {
    std::array<double, Fields> t;
    for (int f = 0; f < Fields; ++f) t[f] = y[i * Fields + f];
    for (int k = column_start_[i]; k < column_start_[i + 1]; ++k) {
      const double* yr = y + static_cast<std::size_t>(row_[k]) * Fields;
      const double v = value_[k];
      for (int f = 0; f < Fields; ++f) t[f] -= v * yr[f];
    }
    for (int f = 0; f < Fields; ++f) y[i * Fields + f] = t[f];
  }
  for (std::size_t c = 0; c < n; ++c) {
    const auto r = static_cast<std::size_t>(permuted_row_[c]) * Fields;
    for (int f = 0; f < Fields; ++f) fields[f][c] = y[r + f];
  }
}

void CellSmoothing::smooth(std::span<const std::span<double>> fields, Work& work) const {
  const auto n = static_cast<std::size_t>(mesh_.n_cells());
  for (const auto& field : fields) {
    if (field.size() != n) {
      throw Error(fmt::format("smoothing: a field of {} values for {} cells", field.size(), n));
    }
  }
  // Four at a time at most: a row of the panel then fits a cache line with room to spare.
  for (std::size_t first = 0; first < fields.size(); first += 4) {
    const std::span<const std::span<double>> part =
        fields.subspan(first, std::min<std::size_t>(4, fields.size() - first));
    switch (part.size()) {
      case 1:
        solve<1>(part, work);
        break;
      case 2:
        solve<2>(part, work);
        break;
      case 3:
        solve<3>(part, work);
        break;
      default:
        solve<4>(part, work);
        break;
    }
  }
}

void CellSmoothing::smooth(std::span<double> phi, Work& work) const {
  const std::array<std::span<double>, 1> one{phi};
  smooth(one, work);
}

}  // namespace ember::coupling
