// The standard error of a time average by batch means (Flyvbjerg & Petersen 1989, J. Chem.
// Phys. 91, 461): a correlated series is cut into blocks of `block` consecutive samples, and the
// error of its mean is the standard deviation of the block means over sqrt(blocks). It holds
// when a block outlasts the series' correlation time (in a bubbling bed, a few bubble periods),
// and needs two blocks or more; the samples of an unfinished last block count in no block.
//
// Usage: BatchMeans<3> b(block); b.add({x, y, z}) per sample; b.standard_error()[k].
#pragma once

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/error.hpp"

namespace ember {

template <std::size_t N>
class BatchMeans {
 public:
  using Values = std::array<double, N>;

  explicit BatchMeans(std::int64_t block) : block_(block) {
    if (block < 1) throw Error("batch means: a block holds at least one sample");
  }

  void add(const Values& v) {
    for (std::size_t k = 0; k < N; ++k) partial_sum_[k] += v[k];
    if (++partial_count_ < block_) return;
    Values mean{};
    for (std::size_t k = 0; k < N; ++k)
      mean[k] = partial_sum_[k] / static_cast<double>(partial_count_);
    means_.push_back(mean);
    partial_sum_ = {};
    partial_count_ = 0;
  }

  // The blocks completed so far.
  [[nodiscard]] std::int64_t blocks() const { return static_cast<std::int64_t>(means_.size()); }

  // sd(block means) / sqrt(blocks) per quantity; NaN with fewer than two blocks, or when the
  // series was not blocked from its start (forget()).
  [[nodiscard]] Values standard_error() const {
    Values se;
    se.fill(std::numeric_limits<double>::quiet_NaN());
    const std::size_t n = means_.size();
    if (!whole_ || n < 2) return se;
    for (std::size_t k = 0; k < N; ++k) {
      double mean = 0;
      for (const Values& m : means_) mean += m[k];
      mean /= static_cast<double>(n);
      double square = 0;
      for (const Values& m : means_) square += (m[k] - mean) * (m[k] - mean);
      se[k] = std::sqrt(square / static_cast<double>(n - 1) / static_cast<double>(n));
    }
    return se;
  }

  // Part of the series went by unblocked (a run resumed from a checkpoint without the blocks):
  // no standard error from here on.
  void forget() {
    whole_ = false;
    means_.clear();
    partial_sum_ = {};
    partial_count_ = 0;
  }
  [[nodiscard]] bool whole() const { return whole_; }

  // For checkpoints: the unfinished block's sums, then the block means, N values each; and the
  // unfinished block's sample count. restore() takes them back (a changed block length closes
  // the unfinished block at its next sample).
  [[nodiscard]] std::vector<double> state() const {
    std::vector<double> out(partial_sum_.begin(), partial_sum_.end());
    for (const Values& m : means_) out.insert(out.end(), m.begin(), m.end());
    return out;
  }
  [[nodiscard]] std::int64_t partial_count() const { return partial_count_; }
  void restore(const std::vector<double>& state, std::int64_t partial_count) {
    if (state.size() < N || state.size() % N != 0 || partial_count < 0) {
      throw InputError(fmt::format(
          "batch means: the saved blocks are not whole ({} values for {} quantities, {} "
          "samples in the last block)",
          state.size(), N, partial_count));
    }
    for (std::size_t k = 0; k < N; ++k) partial_sum_[k] = state[k];
    means_.clear();
    for (std::size_t at = N; at < state.size(); at += N) {
      Values m{};
      for (std::size_t k = 0; k < N; ++k) m[k] = state[at + k];
      means_.push_back(m);
    }
    partial_count_ = partial_count;
    whole_ = true;
  }

 private:
  std::int64_t block_;
  Values partial_sum_{};
  std::int64_t partial_count_ = 0;
  std::vector<Values> means_;
  bool whole_ = true;
};

}  // namespace ember
