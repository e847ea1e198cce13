// Run control end to end on the README's quick case itself (cases/quick/case.yaml: it fills its
// bed of 3,000 beads, then runs the coupled chain with the hot tube): a run stopped at T/2 and
// resumed equals the run done in one go, bit for bit; save-state and stop by signal and by
// control file, and the series carrying on without duplicate or lost rows. Each test fills the
// bed (about 15 s on one core), so the sanitizer suite leaves them to the plain one; the small
// beds of run_control_tests.cpp cover the same paths there.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/pvd_series.hpp"
#include "run_helpers.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;
using namespace ember::app::test;  // NOLINT(google-build-using-namespace): the tests' helpers

const std::string quick_case = std::string(EMBER_SOURCE_DIR) + "/cases/quick/case.yaml";
// One thread: two of these tests may run side by side on the 2-core machine.
const std::string one_thread = " --threads 1";
const std::string passive = "OMP_WAIT_POLICY=PASSIVE";

// The times of the first column of a CSV file with a header line.
std::vector<double> first_column(const fs::path& file) {
  std::istringstream in(read_text(file));
  std::string line;
  std::getline(in, line);
  std::vector<double> t;
  while (std::getline(in, line)) t.push_back(std::stod(line.substr(0, line.find(','))));
  return t;
}

// 0 to T = 0.1 s of the run phase in one go on one thread, and 0 to T/2 (--until 0.05, the
// checkpoint schedule of the case), stopped, then resumed to T on two threads: particles, gas
// fields, tube statistics and every series are the same bit for bit (docs/run-control.md): the
// whole chain gives the same bits on any thread count.
TEST(QuickCase, ResumedRunIsBitIdentical) {
  const fs::path dir = test_folder();
  const Result full =
      ember("run " + quick_case + " -o " + (dir / "full").string() + " --until 0.1" + one_thread,
            passive);
  ASSERT_EQ(full.code, 4) << full.output;  // stopped at --until, short of run.end_time 0.15 s
  const Result half =
      ember("run " + quick_case + " -o " + (dir / "split").string() + " --until 0.05" + one_thread,
            passive);
  ASSERT_EQ(half.code, 4) << half.output;
  const Result rest =
      ember("resume " + (dir / "split").string() + " --until 0.1 --threads 2", passive);
  ASSERT_EQ(rest.code, 4) << rest.output;

  const auto a = io::list_checkpoints(dir / "full");
  const auto b = io::list_checkpoints(dir / "split");
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(b.back().filename(), a.back().filename());
  const io::CheckpointData ca = io::read_checkpoint(a.back());
  expect_same_state(ca, io::read_checkpoint(b.back()));
  EXPECT_EQ(ca.restart.particles.size(), 3000U);
  EXPECT_EQ(ca.restart.extras.real.count("gas/temperature"), 1U);
  EXPECT_EQ(ca.restart.extras.real.count("tube/sums"), 1U);
  for (const char* file :
       {"probes.csv", "tube_profile.csv", "gas_residuals.csv", "gas.pvd", "particles.pvd"}) {
    EXPECT_EQ(read_text(dir / "full" / file), read_text(dir / "split" / file)) << file;
  }
}

// The README's quick case run whole (as tools/quickstart.sh does), its outputs within physical
// bounds (issue 4): every solids fraction of probes.csv and tube_profile.csv in [0, 0.65] (a
// random close packing of discs covers some 0.82 of the plane, but a bin's cells next to the
// tube are never that full; 0.65 is the bound the issue sets), h gas positive and finite, h
// particle finite and not negative (zero where no bead touches a bin), T_bed between the inlet's
// 273 K and the tube's 373 K; and no particle lost: the last snapshot holds the 3,000 beads of
// the fill, the checkpoint the same ids.
TEST(QuickCase, OutputsHoldPhysicalBounds) {
  const fs::path dir = test_folder();
  const fs::path out = dir / "run";
  const Result r = ember("run " + quick_case + " -o " + out.string() + one_thread, passive);
  ASSERT_EQ(r.code, 0) << r.output;

  // The columns of a CSV file (first line the header, '#' lines skipped), by name.
  const auto columns = [](const fs::path& file) {
    std::istringstream in(read_text(file));
    std::vector<std::pair<std::string, std::vector<double>>> table;
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#') continue;
      const bool header = table.empty();
      std::istringstream row(line);
      std::size_t k = 0;
      for (std::string cell; std::getline(row, cell, ','); ++k) {
        if (header) {
          table.emplace_back(cell, std::vector<double>{});
        } else {
          table.at(k).second.push_back(std::stod(cell));
        }
      }
    }
    return table;
  };
  const auto check = [](const std::string& file, const std::string& name,
                        const std::vector<double>& v) {
    ASSERT_FALSE(v.empty()) << file << " " << name;
    for (const double x : v) {
      ASSERT_TRUE(std::isfinite(x)) << file << " " << name;
      if (name.starts_with("solids_fraction")) {
        ASSERT_GE(x, 0.0) << file << " " << name;
        ASSERT_LE(x, 0.65) << file << " " << name;
      } else if (name.starts_with("h_gas")) {
        ASSERT_GT(x, 0.0) << file << " " << name;
      } else if (name.starts_with("h_particle")) {
        ASSERT_GE(x, 0.0) << file << " " << name;
      } else if (name == "bed_temperature") {
        ASSERT_GE(x, 273.0) << file;
        ASSERT_LE(x, 373.0) << file;
      }
    }
  };
  int checked = 0;
  for (const char* file : {"probes.csv", "tube_profile.csv"}) {
    for (const auto& [name, v] : columns(out / file)) {
      check(file, name, v);
      checked += name.starts_with("solids_fraction") || name.starts_with("h_") ? 1 : 0;
    }
  }
  // probes.csv: 3 quantities at 5 angles and on the tube; tube_profile.csv: 3 per bin.
  EXPECT_EQ(checked, 18 + 3);
  // The particle-tube h is not zero everywhere: beads do reach the tube.
  const auto profile = columns(out / "tube_profile.csv");
  double h_particle = 0;
  for (const auto& [name, v] : profile) {
    if (name == "h_particle") {
      for (const double x : v) h_particle = std::max(h_particle, x);
    }
  }
  EXPECT_GT(h_particle, 0.0);

  const auto snapshots = io::PvdSeries::resume(out / "particles.pvd").entries();
  ASSERT_FALSE(snapshots.empty());
  const std::string last = read_text(out / snapshots.back().file);
  EXPECT_NE(last.find("NumberOfPoints=\"3000\""), std::string::npos);
  const io::CheckpointData c = io::read_checkpoint(io::list_checkpoints(out).back());
  ASSERT_EQ(c.restart.particles.size(), 3000U);
  std::vector<std::int64_t> ids = c.restart.particles.id;
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::unique(ids.begin(), ids.end()), ids.end());
}

// Save-state by SIGUSR1 and by a `save_state` file write a checkpoint and go on; stop by
// SIGTERM and by a `stop` file write one and exit with 4; each resume carries the series on:
// probes.csv keeps one row per probes_interval (1 ms), none twice, none lost.
TEST(QuickCase, SaveStateAndStopBySignalAndControlFile) {
  const fs::path dir = test_folder();
  const fs::path out = dir / "run";
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  const auto in_run_phase = [&] {
    return read_text(out / "run.log").find("packed bed written") != std::string::npos &&
           !first_column(out / "probes.csv").empty();
  };
  const auto saved = [&](std::size_t n) {
    return wait_for_seconds(60, [&] {
      return count(read_text(out / "run.log"), "save-state requested: checkpoint") >= n;
    });
  };
  {
    Child run =
        spawn("run " + quick_case + " -o " + out.string() + one_thread, dir / "run.out", passive);
    ASSERT_TRUE(wait_for_seconds(120, in_run_phase)) << read_text(run.log);
    kill(run.pid, SIGUSR1);
    ASSERT_TRUE(saved(1)) << read_text(out / "run.log");
    std::ofstream(out / "save_state").close();
    ASSERT_TRUE(saved(2)) << read_text(out / "run.log");
    EXPECT_FALSE(fs::exists(out / "save_state"));
    kill(run.pid, SIGTERM);
    EXPECT_EQ(run.wait_code(), 4) << read_text(run.log);
  }
  std::string log = read_text(out / "run.log");
  EXPECT_EQ(count(log, "stop requested: checkpoint"), 1U) << log;
  const std::int64_t first_stop = newest_step(out);
  EXPECT_TRUE(io::read_checkpoint(io::list_checkpoints(out).back()).state.run_step > 0);
  {
    Child run = spawn("resume " + out.string() + one_thread, dir / "resume.out", passive);
    ASSERT_TRUE(wait_for_seconds(60, [&] {
      return read_text(out / "run.log").find("resumed from") != std::string::npos &&
             first_column(out / "probes.csv").size() > 5;
    }));
    std::ofstream(out / "stop").close();
    EXPECT_EQ(run.wait_code(), 4) << read_text(run.log);
  }
  EXPECT_FALSE(fs::exists(out / "stop"));
  log = read_text(out / "run.log");
  EXPECT_EQ(count(log, "stop requested: checkpoint"), 2U) << log;
  EXPECT_GT(newest_step(out), first_stop);
  // The last stretch to 0.06 s of the run phase, then the series are checked.
  const Result r = ember("resume " + out.string() + " --until 0.06" + one_thread, passive);
  ASSERT_EQ(r.code, 4) << r.output;
  for (const fs::path& p : io::list_checkpoints(out)) (void)io::read_checkpoint(p);
  const std::vector<double> t = first_column(out / "probes.csv");
  // One row when the run phase begins, then one at every whole ms of the solver's clock to
  // 60 ms into the run phase: 61 rows.
  ASSERT_EQ(t.size(), 61U);
  EXPECT_GT(t[1] - t[0], 0.0);
  EXPECT_LE(t[1] - t[0], 1e-3 + 1e-9);
  for (std::size_t k = 2; k < t.size(); ++k) EXPECT_NEAR(t[k] - t[k - 1], 1e-3, 1e-9) << k;
  const auto snapshots = io::PvdSeries::resume(out / "gas.pvd").entries();
  for (std::size_t k = 1; k < snapshots.size(); ++k) {
    EXPECT_GT(snapshots[k].time, snapshots[k - 1].time) << k;
  }
}

}  // namespace
}  // namespace ember::app
