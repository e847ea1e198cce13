#include "cfd/linear_system.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cfd/face_gather.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"

namespace ember::cfd {

void LinearSystem::clear() {
  std::ranges::fill(diag, 0.0);
  std::ranges::fill(upper, 0.0);
  std::ranges::fill(lower, 0.0);
  std::ranges::fill(source, 0.0);
}

void LinearSystem::multiply_off_diagonal(const mesh::Mesh& m, std::span<const double> x,
                                         std::span<double> y) const {
  // Row P: sum over the internal faces of P of the coefficient of the other cell (upper where
  // P owns the face, lower where it is the neighbour), as a gather per row.
  const int nc = m.n_cells();
  const int ni = m.n_internal_faces();
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
  const int* neighbour = m.neighbour.data();
  const double* up = upper.data();
  const double* low = lower.data();
  parallel_for(nc, [&](int c) {
    double sum = 0.0;
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      if (f >= ni) continue;
      // Chosen by index, not by branch (see face_gather.hpp).
      const int side = owner[f] != c;
      const double coefficient[2] = {up[f], low[f]};
      const int other[2] = {neighbour[f], owner[f]};
      sum += coefficient[side] * x[other[side]];
    }
    y[c] = sum;
  });
}

void LinearSystem::multiply(const mesh::Mesh& m, std::span<const double> x,
                            std::span<double> y) const {
  multiply_off_diagonal(m, x, y);
  const int nc = m.n_cells();
  parallel_for(nc, [&](int c) { y[c] += diag[c] * x[c]; });
}

double LinearSystem::normalised_residual(const mesh::Mesh& m, std::span<const double> x) const {
  const int n = m.n_cells();
  const int ni = m.n_internal_faces();
  // One gather per row gives both A x and the row sum (diagonal plus off-diagonal
  // coefficients): A xbar for the uniform field xbar is xbar times the row sum.
  thread_local std::vector<double> ax, row_sum;
  ax.resize(n);
  row_sum.resize(n);
  const int* offsets = m.cell_face_offsets.data();
  const int* faces = m.cell_faces.data();
  const int* owner = m.owner.data();
  const int* neighbour = m.neighbour.data();
  const double* up = upper.data();
  const double* low = lower.data();
  double* ax_out = ax.data();
  double* sum_out = row_sum.data();
  parallel_for(n, [&](int c) {
    double product = diag[c] * x[c];
    double sum = diag[c];
    for (int k = offsets[c]; k < offsets[c + 1]; ++k) {
      const int f = faces[k];
      if (f >= ni) continue;
      const int side = owner[f] != c;  // by index, not by branch (face_gather.hpp)
      const double coefficient[2] = {up[f], low[f]};
      const int other[2] = {neighbour[f], owner[f]};
      product += coefficient[side] * x[other[side]];
      sum += coefficient[side];
    }
    ax_out[c] = product;
    sum_out[c] = sum;
  });
  const double xbar = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double residual = 0.0;
  double norm = 0.0;
  for (int c = 0; c < n; ++c) {
    const double axbar = row_sum[c] * xbar;
    residual += std::abs(source[c] - ax[c]);
    norm += std::abs(ax[c] - axbar) + std::abs(source[c] - axbar);
  }
  return residual / (norm + 1e-300);
}

SparsityPattern::SparsityPattern(const mesh::Mesh& m) {
  // Build the pattern with each entry's value set to its slot code, then read the codes back to
  // learn where every LDU coefficient lives in Eigen's compressed storage.
  const int nc = m.n_cells();
  const int ni = m.n_internal_faces();
  if (nc < 1) throw Error("cfd: the mesh " + m.source + " has no cells");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(nc + 2 * ni);
  for (int c = 0; c < nc; ++c) triplets.emplace_back(c, c, c + 1.0);
  for (int f = 0; f < ni; ++f) {
    triplets.emplace_back(m.owner[f], m.neighbour[f], nc + f + 1.0);
    triplets.emplace_back(m.neighbour[f], m.owner[f], nc + ni + f + 1.0);
  }
  pattern_.resize(nc, nc);
  pattern_.setFromTriplets(triplets.begin(), triplets.end());
  pattern_.makeCompressed();
  if (pattern_.nonZeros() != nc + 2 * ni) {
    throw Error("cfd: two internal faces join the same pair of cells in " + m.source);
  }
  diag_position_.assign(nc, -1);
  upper_position_.assign(ni, -1);
  lower_position_.assign(ni, -1);
  double* values = pattern_.valuePtr();
  for (int k = 0; k < pattern_.nonZeros(); ++k) {
    const int code = static_cast<int>(std::lround(values[k])) - 1;
    if (code < nc) {
      diag_position_[code] = k;
    } else if (code < nc + ni) {
      upper_position_[code - nc] = k;
    } else {
      lower_position_[code - nc - ni] = k;
    }
    values[k] = 0.0;
  }
}

void SparsityPattern::fill(const LinearSystem& system, SparseMatrix& a) const {
  if (a.nonZeros() != pattern_.nonZeros() || !a.isCompressed()) a = pattern_;
  double* values = a.valuePtr();
  const auto nc = static_cast<std::ptrdiff_t>(diag_position_.size());
  const auto ni = static_cast<std::ptrdiff_t>(upper_position_.size());
  parallel_for(nc, [&](std::ptrdiff_t c) { values[diag_position_[c]] = system.diag[c]; });
  parallel_for(ni, [&](std::ptrdiff_t f) {
    values[upper_position_[f]] = system.upper[f];
    values[lower_position_[f]] = system.lower[f];
  });
}

}  // namespace ember::cfd
