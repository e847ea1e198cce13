#include "cfd/sparse_ldlt.hpp"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>

#include "core/error.hpp"

namespace ember::cfd {

void SparseLdlt::analyse(const SparseMatrix& a) {
  if (a.rows() != a.cols() || !a.isCompressed()) {
    throw Error(fmt::format("sparse LDL^T: a compressed square matrix is needed, got {} x {}",
                            a.rows(), a.cols()));
  }
  const auto n = static_cast<int>(a.rows());
  // Eigen's ordering, and its symmetric permutation applied to the entries' positions in a
  // (exact as doubles): the permuted matrix's entry j is a's entry entry_source_[j].
  Eigen::SimplicialLDLT<SparseMatrix> eigen;
  eigen.analyzePattern(a);
  const auto& p = eigen.permutationP().indices();
  factor_row_.resize(static_cast<std::size_t>(n));
  for (int c = 0; c < n; ++c) factor_row_[c] = p.size() > 0 ? p[c] : c;
  SparseMatrix positions = a;
  for (Eigen::Index k = 0; k < positions.nonZeros(); ++k) {
    positions.valuePtr()[k] = static_cast<double>(k);
  }
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> order(n);
  for (int c = 0; c < n; ++c) order.indices()[c] = factor_row_[c];
  SparseMatrix permuted(n, n);
  permuted.selfadjointView<Eigen::Upper>() =
      positions.selfadjointView<Eigen::Lower>().twistedBy(order);
  permuted.makeCompressed();
  entry_start_.assign(permuted.outerIndexPtr(), permuted.outerIndexPtr() + n + 1);
  entry_row_.assign(permuted.innerIndexPtr(), permuted.innerIndexPtr() + permuted.nonZeros());
  entry_source_.resize(static_cast<std::size_t>(permuted.nonZeros()));
  for (std::size_t j = 0; j < entry_source_.size(); ++j) {
    entry_source_[j] = static_cast<std::int32_t>(permuted.valuePtr()[j]);
  }

  // The elimination tree and each row's pattern, by the walk of Eigen's factorize_preordered:
  // from each entry (i, k), i < k, up the tree to the first node already reached for row k. A
  // parent found during the walk is the one the finished tree has, so the walks are the same.
  std::vector<std::int32_t> parent(static_cast<std::size_t>(n), -1), tags(n), stack(n), path(n);
  std::vector<std::int32_t> count(static_cast<std::size_t>(n), 0);
  pattern_start_.assign(1, 0);
  pattern_.clear();
  for (int k = 0; k < n; ++k) {
    int top = n;
    tags[k] = k;
    for (int q = entry_start_[k]; q < entry_start_[k + 1]; ++q) {
      int i = entry_row_[q];
      if (i >= k) continue;
      int len = 0;
      for (; tags[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        path[len++] = i;
        tags[i] = k;
      }
      while (len > 0) stack[--top] = path[--len];
    }
    for (; top < n; ++top) {
      pattern_.push_back(stack[top]);
      ++count[stack[top]];
    }
    pattern_start_.push_back(static_cast<std::int32_t>(pattern_.size()));
  }
  column_start_.assign(1, 0);
  for (int k = 0; k < n; ++k) column_start_.push_back(column_start_.back() + count[k]);
  row_.resize(static_cast<std::size_t>(column_start_.back()));
  std::ranges::fill(count, 0);
  for (int k = 0; k < n; ++k) {
    for (int t = pattern_start_[k]; t < pattern_start_[k + 1]; ++t) {
      const int i = pattern_[t];
      row_[column_start_[i] + count[i]++] = k;  // rows ascending in each column
    }
  }
  value_.assign(row_.size(), 0.0);
  diagonal_.assign(static_cast<std::size_t>(n), 0.0);
  inverse_diagonal_.assign(static_cast<std::size_t>(n), 0.0);
  filled_.assign(static_cast<std::size_t>(n), 0);
  work_.assign(static_cast<std::size_t>(n), 0.0);
  rows_ = n;
  non_zeros_ = a.nonZeros();
  analysed_ = true;
}

bool SparseLdlt::factorize(const SparseMatrix& a) {
  if (!analysed_for(a)) {
    throw Error(
        fmt::format("sparse LDL^T: a {} x {} matrix of {} entries to factorise, but the "
                    "pattern analysed has {} rows and {} entries",
                    a.rows(), a.cols(), a.nonZeros(), rows_, non_zeros_));
  }
  const auto n = static_cast<int>(rows_);
  const double* from = a.valuePtr();
  double* y = work_.data();
  double* l = value_.data();
  const std::int32_t* l_row = row_.data();
  const std::int32_t* l_start = column_start_.data();
  std::int32_t* filled = filled_.data();
  double* d_of = diagonal_.data();
  // Eigen's SimplicialCholeskyBase::factorize_preordered<true>, statement for statement, with
  // the pattern of each row read instead of walked for.
  for (int k = 0; k < n; ++k) {
    filled[k] = 0;
    for (int q = entry_start_[k]; q < entry_start_[k + 1]; ++q) {
      y[entry_row_[q]] += from[entry_source_[q]];  // A(i, k) of the permuted matrix into y
    }
    double d = y[k];
    y[k] = 0.0;
    for (int t = pattern_start_[k]; t < pattern_start_[k + 1]; ++t) {
      const int i = pattern_[t];
      const double yi = y[i];
      y[i] = 0.0;
      const double l_ki = yi / d_of[i];
      const int end = l_start[i] + filled[i];
      for (int p = l_start[i]; p < end; ++p) y[l_row[p]] -= l[p] * yi;
      d -= l_ki * yi;
      l[end] = l_ki;
      ++filled[i];
    }
    d_of[k] = d;
    if (d == 0.0) {
      std::ranges::fill(work_, 0.0);  // the rows after k left y as they found it: clear it all
      return false;
    }
  }
  for (int k = 0; k < n; ++k) inverse_diagonal_[k] = 1.0 / d_of[k];  // Eigen's D^-1 (products)
  return true;
}

template <int Fields>
void SparseLdlt::solve_panel(double* y) const {
  const auto n = static_cast<std::size_t>(rows_);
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
}

void SparseLdlt::solve_panel(std::span<double> panel, int fields) const {
  if (fields < 1 || fields > kMaxFields ||
      panel.size() != static_cast<std::size_t>(rows_) * static_cast<std::size_t>(fields)) {
    throw Error(fmt::format("sparse LDL^T: a panel of {} values for {} rows and {} fields",
                            panel.size(), rows_, fields));
  }
  switch (fields) {
    case 1:
      solve_panel<1>(panel.data());
      break;
    case 2:
      solve_panel<2>(panel.data());
      break;
    case 3:
      solve_panel<3>(panel.data());
      break;
    default:
      solve_panel<4>(panel.data());
      break;
  }
}

void SparseLdlt::solve(std::span<const double> b, std::span<double> x) {
  const auto n = static_cast<std::size_t>(rows_);
  if (b.size() != n || x.size() != n) {
    throw Error(fmt::format("sparse LDL^T: vectors of {} and {} values for {} rows", b.size(),
                            x.size(), n));
  }
  panel_.resize(n);
  for (std::size_t c = 0; c < n; ++c) panel_[static_cast<std::size_t>(factor_row_[c])] = b[c];
  solve_panel<1>(panel_.data());
  for (std::size_t c = 0; c < n; ++c) x[c] = panel_[static_cast<std::size_t>(factor_row_[c])];
}

}  // namespace ember::cfd
