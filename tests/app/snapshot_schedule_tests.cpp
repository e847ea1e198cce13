// The schedule of the snapshot series and of probes.csv (app/snapshot_series.hpp): one sample per
// interval however far the simulated clock, a sum of many steps, has drifted from the multiples.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "app/snapshot_series.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;

// Case 1's clocks: 20 s in DEM steps of 5e-6 s summed one by one (as the run's clock is), a gas
// step every 10 of them, snapshots every 0.1 s: 201 of them (0, 0.1, ..., 20 s), none twice,
// each within half a gas step of its multiple. Before next_due_time every snapshot after some
// 5 s was written twice, one gas step apart (the clock 1e-10 s below the multiples).
TEST(SnapshotSchedule, OneSnapshotPerIntervalOnADriftingClock) {
  const fs::path dir = fs::temp_directory_path() / "ember_test_snapshot_schedule";
  fs::remove_all(dir);
  std::vector<double> times;
  const double dem_step = 5e-6, gas_step = 10 * dem_step, interval = 0.1;
  SnapshotSeries series(dir, "gas", "vtu", interval,
                        [&](const fs::path&, double t) { times.push_back(t); });
  double t = 0;
  series.maybe_write(t, gas_step);
  for (int step = 0; step < 400000; ++step) {
    for (int k = 0; k < 10; ++k) t += dem_step;
    series.maybe_write(t, gas_step);
  }
  EXPECT_GT(std::abs(t - 20.0), 1e-11);  // the clock has drifted
  ASSERT_EQ(times.size(), 201U);
  for (std::size_t i = 0; i < times.size(); ++i) {
    EXPECT_NEAR(times[i], interval * static_cast<double>(i), 0.5 * gas_step) << i;
  }
  fs::remove_all(dir);
}

// probes.csv's rows (every 1 ms, the gas step 5e-5 s) on the same clock: 20,001 rows.
TEST(SnapshotSchedule, OneProbeRowPerIntervalOnADriftingClock) {
  const double dem_step = 5e-6, gas_step = 10 * dem_step, every = 1e-3;
  double t = 0, next = 0;
  int rows = 0, twice = 0;
  double last = -1;
  for (int step = 0; step <= 400000; ++step) {
    if (step > 0) {
      for (int k = 0; k < 10; ++k) t += dem_step;
    }
    if (t + 0.5 * gas_step >= next) {  // GasRun::sample's test
      twice += last >= 0 && t - last < 0.5 * every;
      last = t;
      ++rows;
      next = next_due_time(t, gas_step, every);
    }
  }
  EXPECT_EQ(rows, 20001);
  EXPECT_EQ(twice, 0);
}

}  // namespace
}  // namespace ember::app
