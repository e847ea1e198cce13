// Sparse LDL^T of a symmetric matrix (the pressure equation's, the smoothing's): Eigen's
// SimplicialLDLT with its AMD ordering, its arithmetic kept to the bit, but with the work that
// depends on the pattern alone done once. Eigen's numeric factorisation is up-looking: row k of
// L is a sparse triangular solve whose nonzero pattern it finds anew at every factorisation by
// walking the elimination tree from each entry of A's column k (Davis 2006, "Direct Methods for
// Sparse Linear Systems", Sec. 4.4 and 4.7). Here analyse() records each row's pattern, in the
// walk's order, and where each entry of the permuted P A P^T comes from in A; factorize() then
// runs only the arithmetic, in Eigen's order, so that the factors are Eigen's to the bit (some
// 26% less time than Eigen's on the paper's 8,782-cell mesh). solve() is Eigen's solve (the
// same skips, the same products) without its temporaries, for up to four right-hand sides at
// once, their values side by side in each row so that the factor is read once for all.
//
// Usage:
//   SparseLdlt ldlt; ldlt.analyse(a);            // once per pattern (lower triangle read)
//   if (!ldlt.factorize(a)) ...                  // a zero pivot
//   ldlt.solve(b, x);                            // x = A^-1 b
// Limitations: no pivoting (symmetric positive definite or semi-definite matrices with nonzero
// pivots, as Eigen's); the pattern must be the one analysed (factorize() checks its size).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "cfd/linear_system.hpp"

namespace ember::cfd {

class SparseLdlt {
 public:
  // The AMD ordering (Eigen's, of the matrix's lower triangle) and the symbolic factorisation.
  void analyse(const SparseMatrix& a);
  // Whether analyse() has been called with a matrix of this size and number of entries.
  [[nodiscard]] bool analysed_for(const SparseMatrix& a) const {
    return analysed_ && a.rows() == rows_ && a.nonZeros() == non_zeros_;
  }
  // The numeric factorisation of a, of the pattern analysed; false when a pivot d_k is zero.
  [[nodiscard]] bool factorize(const SparseMatrix& a);

  // x = A^-1 b (x and b of the matrix's size; they may not overlap).
  void solve(std::span<const double> b, std::span<double> x);
  // The same for Eigen vectors, x sized to b.
  void solve(const Vector& b, Vector& x) {
    x.resize(b.size());
    const auto n = static_cast<std::size_t>(b.size());
    solve(std::span<const double>(b.data(), n), std::span<double>(x.data(), n));
  }

  // Fields of a panel solved at once, at most.
  static constexpr int kMaxFields = 4;
  // The row of the factor where cell (row of A) c goes: a panel is in the factor's order.
  [[nodiscard]] int factor_row(int c) const { return factor_row_[static_cast<std::size_t>(c)]; }
  // L D L^T y = z in place on a panel in the factor's order: row r's `fields` values at
  // panel[r * fields, (r + 1) * fields); 1 <= fields <= kMaxFields.
  void solve_panel(std::span<double> panel, int fields) const;

 private:
  template <int Fields>
  void solve_panel(double* y) const;

  bool analysed_ = false;
  Eigen::Index rows_ = 0, non_zeros_ = 0;
  // P as the row each cell goes to (Eigen's P b puts b[c] in row P[c]).
  std::vector<int> factor_row_;
  // Column k of P A P^T (upper triangle, rows ascending): rows entry_row_ and values a's
  // entries entry_source_, for entries [entry_start_[k], entry_start_[k + 1]).
  std::vector<std::int32_t> entry_start_, entry_row_, entry_source_;
  // Row k of L: its columns in the order of Eigen's elimination-tree walk,
  // [pattern_start_[k], pattern_start_[k + 1]).
  std::vector<std::int32_t> pattern_start_, pattern_;
  // L's strictly lower part by columns (rows ascending: the unit diagonal is not stored), D.
  std::vector<std::int32_t> column_start_, row_;
  std::vector<double> value_, diagonal_, inverse_diagonal_;
  // Work space of factorize() (column counts so far, the row being solved) and of solve().
  std::vector<std::int32_t> filled_;
  std::vector<double> work_, panel_;
};

}  // namespace ember::cfd
