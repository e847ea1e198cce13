// The standard error of a time average by batch means (core/batch_means.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/batch_means.hpp"

namespace ember {
namespace {

// Four blocks of five samples at 1, 2, 3, 4 (and ten times that): the block means are those
// values, their standard deviation sqrt(5/3), so the error is sqrt(5/3) / 2 (by hand). The
// three samples of an unfinished fifth block count in no block.
TEST(BatchMeans, StandardErrorOfKnownBlocks) {
  BatchMeans<2> b(5);
  for (int block = 1; block <= 4; ++block) {
    for (int i = 0; i < 5; ++i) b.add({block * 1.0, block * 10.0});
  }
  for (int i = 0; i < 3; ++i) b.add({100.0, 1000.0});
  EXPECT_EQ(b.blocks(), 4);
  EXPECT_NEAR(b.standard_error()[0], std::sqrt(5.0 / 3.0) / 2.0, 1e-14);
  EXPECT_NEAR(b.standard_error()[1], 10.0 * std::sqrt(5.0 / 3.0) / 2.0, 1e-13);
}

// White noise of standard deviation 2: the error of the mean of n samples is 2 / sqrt(n)
// whatever the block (the estimate's own scatter with 1,000 blocks is some 2%).
TEST(BatchMeans, WhiteNoiseGivesSigmaOverRootN) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  const int n = 100000;
  BatchMeans<1> b(100);
  for (int i = 0; i < n; ++i) b.add({noise(rng)});
  EXPECT_NEAR(b.standard_error()[0] / (2.0 / std::sqrt(n)), 1.0, 0.1);
}

// A correlated series, x_t = phi x_(t-1) + e_t (AR(1), phi = 0.9, unit noise): the variance of
// its mean over n samples is sigma_x^2 (1 + phi) / (1 - phi) / n, sigma_x^2 = 1 / (1 - phi^2)
// (Priestley 1981, Sec. 5.3.2). Blocks much longer than its correlation time (about 10
// samples) give that; blocks of one sample, the naive error, are low by sqrt(19) = 4.4.
TEST(BatchMeans, LongBlocksGiveTheErrorOfACorrelatedSeries) {
  const double phi = 0.9;
  const int n = 200000;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  BatchMeans<1> long_blocks(500), single(1);
  double x = 0;
  for (int i = 0; i < 1000; ++i) x = phi * x + noise(rng);  // forget the start
  for (int i = 0; i < n; ++i) {
    x = phi * x + noise(rng);
    long_blocks.add({x});
    single.add({x});
  }
  const double exact = std::sqrt(1.0 / (1.0 - phi * phi) * (1.0 + phi) / (1.0 - phi) / n);
  EXPECT_NEAR(long_blocks.standard_error()[0] / exact, 1.0, 0.12);
  EXPECT_NEAR(single.standard_error()[0] / exact, 1.0 / std::sqrt(19.0), 0.03);
}

// A checkpoint in the middle of a block: the series resumed from state() and partial_count()
// gives the same blocks and the same error to the bit.
TEST(BatchMeans, ResumedSeriesGivesTheSameBits) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::array<double, 3>> series(5000);
  for (auto& v : series) v = {u(rng), 10 * u(rng), u(rng) - 0.5};
  BatchMeans<3> whole(64), first(64);
  for (const auto& v : series) whole.add(v);
  for (std::size_t i = 0; i < 1237; ++i) first.add(series[i]);
  BatchMeans<3> resumed(64);
  resumed.restore(first.state(), first.partial_count());
  for (std::size_t i = 1237; i < series.size(); ++i) resumed.add(series[i]);
  EXPECT_EQ(resumed.blocks(), whole.blocks());
  EXPECT_EQ(resumed.state(), whole.state());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(resumed.standard_error()[k], whole.standard_error()[k]);
  }
}

// No error from fewer than two blocks, nor once part of the series went by unblocked; a block
// of no samples and a torn checkpoint are refused.
TEST(BatchMeans, NoErrorWithoutTwoWholeBlocks) {
  BatchMeans<1> b(10);
  for (int i = 0; i < 19; ++i) b.add({1.0 * i});
  EXPECT_TRUE(std::isnan(b.standard_error()[0]));
  b.add({19.0});
  EXPECT_FALSE(std::isnan(b.standard_error()[0]));
  b.forget();
  for (int i = 0; i < 50; ++i) b.add({1.0 * i});
  EXPECT_FALSE(b.whole());
  EXPECT_TRUE(std::isnan(b.standard_error()[0]));
  EXPECT_THROW(BatchMeans<1>(0), Error);
  BatchMeans<2> c(4);
  EXPECT_THROW(c.restore({1.0, 2.0, 3.0}, 1), InputError);
  EXPECT_THROW(c.restore({1.0, 2.0}, -1), InputError);
}

}  // namespace
}  // namespace ember
