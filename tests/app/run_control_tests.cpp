// Run control end to end (docs/run-control.md): checkpoints on a schedule, a run stopped and
// resumed bit for bit like the uninterrupted one (1 and 2 threads), mismatched checkpoints
// refused, save-state and stop by signal and by control file, and failures (a too fast
// particle, a non-finite state, a particle leaving the domain) stopping with a message, exit
// code 3 and a loadable last checkpoint. Beds are written by the tests (restart.read) so that
// no test waits for a fill.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "checkpoint_watch.hpp"
#include "core/error.hpp"
#include "dem/insertion.hpp"
#include "io/checkpoint.hpp"
#include "io/pvd_series.hpp"
#include "io/restart.hpp"
#include "run_helpers.hpp"

namespace ember::app {
namespace {

namespace fs = std::filesystem;
using namespace ember::app::test;  // NOLINT(google-build-using-namespace): the tests' helpers

// `count` glass beads of 1 mm on a lattice from the floor of the quick case's bed up, around
// its tube, with small deterministic velocities; `velocity(i)` may override particle i's.
template <typename Velocity>
void write_bed(const fs::path& file, int count, Velocity velocity, double spacing = 1.0e-3) {
  const double r = 5e-4, m = dem::sphere_mass(r, 2600);
  dem::ParticleStore2 p;
  int i = 0;
  for (int row = 0; i < count; ++row) {
    for (int col = 0; i < count; ++col) {
      const double x = 6e-4 + col * spacing, y = 6e-4 + row * spacing;
      if (x > 0.06 - 6e-4) break;
      if (std::hypot(x - 0.03, y - 0.035) < 6e-3 + r + 2e-4) continue;
      p.add(i + 1, Vec2{{x, y}}, r, m, dem::sphere_inertia(m, r), 800 * m, 273.0);
      p.v[0][i] = 0.05 * std::sin(1.3 * i);
      p.v[1][i] = 0.05 * std::cos(0.7 * i);
      velocity(p, static_cast<std::size_t>(i));
      ++i;
    }
  }
  io::write_restart(file, p, io::RestartInfo{0.0, 0, "bed", ""});
}
void write_bed(const fs::path& file, int count) {
  write_bed(file, count, [](dem::ParticleStore2&, std::size_t) {});
}

// A case beside the quick case's mesh that starts from dir/bed.h5; `extra` is appended.
fs::path write_case(const fs::path& dir, const std::string& name, double end_time,
                    const std::string& extra = "",
                    const std::string& walls =
                        "[{patch: inlet}, {patch: walls}, {patch: outlet}, "
                        "{patch: tube, thermal: fixed, temperature: 373.0}]",
                    const std::string& run_extra = "") {
  fs::copy_file(fs::path(EMBER_SOURCE_DIR) / "cases/quick/bed_with_tube.geo",
                dir / "bed_with_tube.geo", fs::copy_options::overwrite_existing);
  fs::path file = dir / (name + ".yaml");
  std::ofstream(file) << "name: " << name << "\n"
                      << "mesh: {file: bed_with_tube.geo}\n"
                      << "walls: " << walls << "\n"
                      << "particles: {diameter: 1.0e-3, density: 2600, conductivity: 0.77,\n"
                         "            heat_capacity: 800, initial_temperature: 273}\n"
                      << "contact: {normal_stiffness: 1.0e4, restitution: 0.9, "
                         "sliding_friction: 0.3, rolling_friction: 5.0e-5}\n"
                      << "dem: {time_step: 5.0e-6}\n"
                      << "restart: {read: bed.h5}\n"
                      << "run: {end_time: " << end_time << run_extra << "}\n"
                      << extra;
  return file;
}

// 0 to T in one go, and 0 to T/2 (--until), stopped, then resumed to T: the final checkpoints
// are equal bit for bit, and the .pvd series lists the same snapshots (none twice, none lost).
void check_bit_identical_resume(int threads) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 2100);  // above the 2,048 items from which loops run threaded
  const fs::path c = write_case(dir, "resume", 0.03,
                                "output: {particles_interval: 0.0021}\n"
                                "checkpoint: {interval: 0.005, keep: 2}\n");
  const std::string t = " --threads " + std::to_string(threads);
  const Result full = ember("run " + c.string() + " -o " + (dir / "full").string() + t);
  ASSERT_EQ(full.code, 0) << full.output;
  EXPECT_NE(full.output.find("(" + std::to_string(threads) + " threads)"), std::string::npos)
      << full.output;
  const Result half =
      ember("run " + c.string() + " -o " + (dir / "split").string() + " --until 0.015" + t);
  ASSERT_EQ(half.code, 4) << half.output;
  EXPECT_NE(half.output.find("ember resume"), std::string::npos) << half.output;
  EXPECT_EQ(newest_step(dir / "split"), 3000);
  const Result rest = ember("resume " + (dir / "split").string() + t);
  ASSERT_EQ(rest.code, 0) << rest.output;
  EXPECT_NE(rest.output.find("(" + std::to_string(threads) + " threads)"), std::string::npos)
      << rest.output;

  const auto a = io::list_checkpoints(dir / "full");
  const auto b = io::list_checkpoints(dir / "split");
  ASSERT_EQ(a.size(), 2U);  // checkpoint.keep
  ASSERT_EQ(b.size(), 2U);
  EXPECT_EQ(a.back().filename(), "checkpoint_0000006000.h5");
  EXPECT_EQ(b.back().filename(), "checkpoint_0000006000.h5");
  expect_same_state(io::read_checkpoint(a.back()), io::read_checkpoint(b.back()));

  const auto pa = io::PvdSeries::resume(dir / "full/particles.pvd").entries();
  const auto pb = io::PvdSeries::resume(dir / "split/particles.pvd").entries();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t k = 0; k < pa.size(); ++k) {
    EXPECT_EQ(pa[k].time, pb[k].time) << k;
    EXPECT_EQ(pa[k].file, pb[k].file) << k;
    EXPECT_EQ(read_text(dir / "full" / pa[k].file), read_text(dir / "split" / pb[k].file)) << k;
  }
  EXPECT_EQ(pa.size(), 16U);  // t = 0, 0.0021, ..., 0.0294 and the final one at 0.03

  // Going back to an earlier checkpoint of the finished run: the snapshots and the checkpoint
  // after it are dropped, and the run ends as before, bit for bit, with the same series.
  if (threads == 1) {
    const io::CheckpointData end = io::read_checkpoint(a.back());
    const Result again = ember("run " + c.string() + " --restart " + a.front().string() + " -o " +
                               (dir / "full").string() + t);
    ASSERT_EQ(again.code, 0) << again.output;
    EXPECT_NE(again.output.find("removing " + a.back().string()), std::string::npos)
        << again.output;
    expect_same_state(io::read_checkpoint(a.back()), end);
    const auto pc = io::PvdSeries::resume(dir / "full/particles.pvd").entries();
    ASSERT_EQ(pc.size(), pa.size());
    for (std::size_t k = 0; k < pa.size(); ++k) EXPECT_EQ(pc[k].time, pa[k].time) << k;
  }
}

TEST(RunControl, ResumeIsBitIdenticalOneThread) { check_bit_identical_resume(1); }
TEST(RunControl, ResumeIsBitIdenticalTwoThreads) { check_bit_identical_resume(2); }

// The same with the gas on (the quick case's gas, inlet 1.2 m/s, k-epsilon, energy, a hot tube):
// particles, gas fields, tube statistics, probes.csv, tube_profile.csv and the gas series of a
// run stopped at T/2 and resumed equal those of the run done in one go, bit for bit; so do the
// standard errors' blocks (6 gas steps each: 3 whole blocks and 3 samples at the stop).
const std::string coupled_gas =
    "gas:\n"
    "  boundaries:\n"
    "    - {patch: inlet, type: velocity_inlet, velocity: [0.0, 1.2], temperature: 273}\n"
    "    - {patch: outlet, type: pressure_outlet}\n"
    "    - {patch: walls, type: wall}\n"
    "    - {patch: tube, type: wall, temperature: 373.0}\n"
    "tube: {patch: tube, centre: [0.03, 0.035], statistics_start: 0.001, probes_interval: "
    "2.0e-4, block_time: 3.0e-4}\n";

void check_bit_identical_coupled_resume(int threads) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 2100);
  const std::string& gas = coupled_gas;
  const fs::path c = write_case(dir, "coupled", 0.004,
                                gas +
                                    "output: {particles_interval: 0.0015, gas_interval: 0.0015}\n"
                                    "checkpoint: {interval: 0.001, keep: 2}\n");
  const std::string t = " --threads " + std::to_string(threads);
  const Result full = ember("run " + c.string() + " -o " + (dir / "full").string() + t);
  ASSERT_EQ(full.code, 0) << full.output;
  const Result half =
      ember("run " + c.string() + " -o " + (dir / "split").string() + " --until 0.002" + t);
  ASSERT_EQ(half.code, 4) << half.output;
  const Result rest = ember("resume " + (dir / "split").string() + t);
  ASSERT_EQ(rest.code, 0) << rest.output;

  const auto a = io::list_checkpoints(dir / "full");
  const auto b = io::list_checkpoints(dir / "split");
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(a.back().filename(), "checkpoint_0000000800.h5");
  EXPECT_EQ(b.back().filename(), a.back().filename());
  const io::CheckpointData ca = io::read_checkpoint(a.back());
  expect_same_state(ca, io::read_checkpoint(b.back()));
  EXPECT_EQ(ca.restart.extras.real.count("gas/ux"), 1U);
  EXPECT_EQ(ca.restart.extras.real.count("tube/sums"), 1U);
  EXPECT_EQ(ca.restart.extras.real.at("tube/blocks").size(), 3U * (1 + 10));  // 60 samples
  for (const char* file : {"probes.csv", "tube_profile.csv", "gas.pvd"}) {
    EXPECT_EQ(read_text(dir / "full" / file), read_text(dir / "split" / file)) << file;
  }
  // The standard errors of the tube averages, from the 10 blocks, the same in both runs.
  const auto errors = [](const fs::path& summary) {
    const std::string text = read_text(summary);
    const auto at = text.find("\"standard_error\"");
    return at == std::string::npos ? std::string() : text.substr(at, text.find('}', at) - at);
  };
  const std::string full_errors = errors(dir / "full/summary.json");
  EXPECT_NE(full_errors.find("\"h_gas\": "), std::string::npos) << full_errors;
  EXPECT_EQ(full_errors.find("null"), std::string::npos) << full_errors;
  EXPECT_EQ(errors(dir / "split/summary.json"), full_errors);
  // One probe row per 2e-4 s from t = 0 of the run phase to 0.004 s, and the header.
  const std::string probes = read_text(dir / "full/probes.csv");
  EXPECT_EQ(std::count(probes.begin(), probes.end(), '\n'), 1 + 21);
}

TEST(RunControl, CoupledResumeIsBitIdenticalOneThread) { check_bit_identical_coupled_resume(1); }
TEST(RunControl, CoupledResumeIsBitIdenticalTwoThreads) { check_bit_identical_coupled_resume(2); }

// probes.csv's last three columns are the tube averages of each sample: with a row every gas
// step, their means over the statistics window are summary.json's tube figures (the same samples,
// averaged over bins and time in the other order; both printed to 6 digits, hence 2e-5). A run
// whose probes.csv has the layout before those columns (session 13 and earlier) resumes writing
// that layout, its rows those of the new layout less the last three values.
TEST(RunControl, ProbesCarryTheTubeAveragesOfTheSummary) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 2100);
  std::string gas = coupled_gas;
  gas.replace(gas.find("probes_interval: 2.0e-4"), 23, "probes_interval: 5.0e-5");
  const fs::path c =
      write_case(dir, "tube_columns", 0.003, gas + "checkpoint: {interval: 0.001, keep: 2}\n");
  ASSERT_EQ(ember("run " + c.string() + " -o " + (dir / "full").string()).code, 0);

  const auto rows = [](const fs::path& file) {
    std::vector<std::vector<std::string>> out;
    std::istringstream text(read_text(file));
    for (std::string line; std::getline(text, line);) {
      std::vector<std::string> cells;
      std::istringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      out.push_back(cells);
    }
    return out;
  };
  const auto table = rows(dir / "full/probes.csv");
  ASSERT_GT(table.size(), 2U);
  const std::vector<std::string> tail(table[0].end() - 3, table[0].end());
  EXPECT_EQ(tail,
            (std::vector<std::string>{"solids_fraction_tube", "h_gas_tube", "h_particle_tube"}));
  std::array<double, 3> sum{};
  int samples = 0;
  for (std::size_t r = 1; r < table.size(); ++r) {
    ASSERT_EQ(table[r].size(), table[0].size()) << r;
    if (std::stod(table[r][0]) < 0.001 - 2.5e-5) continue;  // before statistics_start
    for (std::size_t q = 0; q < 3; ++q) sum.at(q) += std::stod(table[r][table[r].size() - 3 + q]);
    ++samples;
  }
  const std::string summary = read_text(dir / "full/summary.json");
  const std::string tube = summary.substr(summary.find("\"tube\""));
  const auto value = [&](const std::string& key) {
    const auto at = tube.find("\"" + key + "\": ");
    EXPECT_NE(at, std::string::npos) << key;
    return std::stod(tube.substr(at + key.size() + 4));
  };
  EXPECT_EQ(samples, static_cast<int>(value("samples")));
  const std::array<const char*, 3> keys{"solids_fraction", "h_gas", "h_particle"};
  for (std::size_t q = 0; q < 3; ++q) {
    const double expected = value(keys.at(q));
    // The lattice bed leaves a gap around the tube: no particle touches it this early, h
    // particle is 0 in both.
    if (q < 2) {
      EXPECT_GT(expected, 0.0) << keys.at(q);
    }
    EXPECT_NEAR(sum.at(q) / samples, expected, 2e-5 * expected) << keys.at(q);
  }

  // The legacy layout: the half run's probes.csv rewritten without the tube columns, resumed.
  const fs::path split = dir / "split";
  ASSERT_EQ(ember("run " + c.string() + " -o " + split.string() + " --until 0.0015").code, 4);
  const auto strip = [](std::vector<std::string> cells) {
    cells.resize(cells.size() - 3);
    std::string line;
    for (const auto& cell : cells) line += (line.empty() ? "" : ",") + cell;
    return line + "\n";
  };
  std::string legacy, expected;
  for (const auto& r : rows(split / "probes.csv")) legacy += strip(r);
  std::ofstream(split / "probes.csv", std::ios::binary) << legacy;
  const Result rest = ember("resume " + split.string());
  ASSERT_EQ(rest.code, 0) << rest.output;
  for (const auto& r : table) expected += strip(r);
  EXPECT_EQ(read_text(split / "probes.csv"), expected);
}

// A checkpoint of another case, of another version of the same case, or damaged is refused
// with exit code 2 and a message that says why; the folder's run is left as it was.
TEST(RunControl, MismatchedCheckpointsAreRefused) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 200);
  const fs::path c = write_case(dir, "first", 0.002);
  ASSERT_EQ(ember("run " + c.string() + " -o " + (dir / "a").string()).code, 0);
  const fs::path ck = dir / "a/checkpoint_0000000400.h5";
  ASSERT_TRUE(fs::exists(ck));

  const fs::path other = write_case(dir, "second", 0.002);
  Result r =
      ember("run " + other.string() + " --restart " + ck.string() + " -o " + (dir / "b").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("checkpoint of case 'first', not of case 'second'"), std::string::npos)
      << r.output;

  const fs::path changed = write_case(dir, "first", 0.004);
  r = ember("run " + changed.string() + " --restart " + ck.string() + " -o " +
            (dir / "c").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("checkpoint written from another version of case 'first'"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("end_time"), std::string::npos) << r.output;

  const fs::path truncated = dir / "truncated.h5";
  const std::string bytes = read_text(ck);
  std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  r = ember("run " + c.string() + " --restart " + truncated.string() + " -o " +
            (dir / "d").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not a readable ember restart file"), std::string::npos) << r.output;

  r = ember("run " + c.string() + " --restart " + (dir / "bed.h5").string() + " -o " +
            (dir / "e").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("not an ember checkpoint"), std::string::npos) << r.output;

  r = ember("resume " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("holds no checkpoint"), std::string::npos) << r.output;

  r = ember("resume " + (dir / "a").string());  // already at its end
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("nothing to resume"), std::string::npos) << r.output;
}

// The gas state of a checkpoint is stored by cell and by face, with the fingerprint of the mesh
// it was saved on (mesh::mesh_fingerprint): a checkpoint whose fingerprint is not the case mesh's,
// or that has none (an ember before the mesh's cells were numbered by position), is refused with
// exit code 2, the dataset named; the one as written resumes.
TEST(RunControl, CheckpointOfAnotherMeshNumberingIsRefused) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 200);
  const fs::path c = write_case(dir, "gas", 0.0004, coupled_gas);
  ASSERT_EQ(ember("run " + c.string() + " -o " + (dir / "a").string() + " --until 0.0002").code, 4);
  const auto saved = io::list_checkpoints(dir / "a");
  ASSERT_FALSE(saved.empty());
  const io::CheckpointData ck = io::read_checkpoint(saved.back());
  ASSERT_EQ(ck.restart.extras.integer.count("gas/mesh_fingerprint"), 1U);
  const auto rewrite = [&](const fs::path& file, const auto& change) {
    io::RestartExtras extras = ck.restart.extras;
    change(extras);
    io::write_checkpoint(file, ck.restart.particles, ck.restart.info, extras, ck.state);
    return ember("run " + c.string() + " --restart " + file.string() + " -o " +
                 (dir / file.stem()).string());
  };
  Result r = rewrite(dir / "other.h5",
                     [](io::RestartExtras& e) { e.integer["gas/mesh_fingerprint"][0] ^= 1; });
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("other.h5: dataset /gas/mesh_fingerprint is"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("saved on another mesh"), std::string::npos) << r.output;
  r = rewrite(dir / "old.h5",
              [](io::RestartExtras& e) { e.integer.erase("gas/mesh_fingerprint"); });
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("old.h5: dataset /gas/mesh_fingerprint is missing"), std::string::npos)
      << r.output;
  r = rewrite(dir / "same.h5", [](io::RestartExtras&) {});
  EXPECT_EQ(r.code, 0) << r.output;
}

// A long run on a small bed, for the requests from outside.
fs::path long_case(const fs::path& dir) {
  write_bed(dir / "bed.h5", 300);
  return write_case(dir, "long", 100.0, "checkpoint: {interval: 0.0025, keep: 50}\n");
}

// SIGUSR1 writes a checkpoint off the schedule and the run goes on; SIGINT writes one and exits
// with 4; the checkpoint resumes.
TEST(RunControl, SaveStateAndStopBySignal) {
  const fs::path dir = test_folder();
  const fs::path c = long_case(dir);
  const fs::path out = dir / "run";
  Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
  ASSERT_TRUE(wait_for([&] { return newest_step(out) >= 500; }));
  kill(run.pid, SIGUSR1);
  ASSERT_TRUE(wait_for([&] {
    return read_text(run.log).find("save-state requested: checkpoint") != std::string::npos;
  }));
  kill(run.pid, SIGINT);
  EXPECT_EQ(run.wait_code(), 4);
  const std::string text = read_text(run.log);
  EXPECT_NE(text.find("save-state requested: checkpoint"), std::string::npos) << text;
  EXPECT_NE(text.find("stop requested: checkpoint"), std::string::npos) << text;
  const std::int64_t stopped = newest_step(out);
  ASSERT_GT(stopped, 500);

  const Result r = ember("resume " + out.string() + " --until " +
                         std::to_string((static_cast<double>(stopped) + 200) * 5e-6));
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  EXPECT_EQ(newest_step(out), stopped + 200);
}

// The same by control files: `save_state` (removed once seen) and `stop`.
TEST(RunControl, SaveStateAndStopByControlFile) {
  const fs::path dir = test_folder();
  const fs::path c = long_case(dir);
  const fs::path out = dir / "run";
  Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
  ASSERT_TRUE(wait_for([&] { return newest_step(out) >= 500; }));
  std::ofstream(out / "save_state").close();
  ASSERT_TRUE(wait_for([&] { return !fs::exists(out / "save_state"); }));
  std::ofstream(out / "stop").close();
  EXPECT_EQ(run.wait_code(), 4);
  EXPECT_FALSE(fs::exists(out / "stop"));
  const std::string text = read_text(run.log);
  EXPECT_NE(text.find("save-state requested: checkpoint"), std::string::npos) << text;
  EXPECT_NE(text.find("stop requested: checkpoint"), std::string::npos) << text;
  const std::int64_t stopped = newest_step(out);
  EXPECT_EQ(stopped % 200, 0);  // control files are looked for every 200 steps
  const Result r = ember("resume " + out.string() + " --until " +
                         std::to_string((static_cast<double>(stopped) + 100) * 5e-6));
  EXPECT_EQ(r.code, 4) << r.output;
}

// A case that fills its own bed of 300 beads (dropped from 45-75 mm above the floor, around
// the tube), then runs 0.002 s; checkpoints every 0.02 s, so several fall within the fill.
fs::path write_filling_case(const fs::path& dir, double settle_kinetic_energy = 2.0e-11) {
  fs::path c = write_case(dir, "filling", 0.002, "checkpoint: {interval: 0.02, keep: 3}\n");
  std::string text = read_text(c);
  const std::string from = "restart: {read: bed.h5}";
  text.replace(text.find(from), from.size(),
               fmt::format("fill: {{count: 300, region: {{min: [0.001, 0.045], max: [0.059, "
                           "0.075]}}, settle_kinetic_energy: {}, max_time: 100.0}}\n"
                           "restart: {{write: packed_bed.h5}}",
                           settle_kinetic_energy));
  std::ofstream(c) << text;
  return c;
}

// A stop while the bed is being filled writes a checkpoint of the fill and exits with 4;
// resumed, the fill goes on, settles, writes the packed bed and runs to the end.
TEST(RunControl, StopWhileFillingWritesACheckpointAndResumes) {
  const fs::path dir = test_folder();
  const fs::path c = write_filling_case(dir);
  const fs::path out = dir / "run";
  Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
  ASSERT_TRUE(wait_for([&] { return read_text(run.log).find("settling:") != std::string::npos; }));
  std::ofstream(out / "stop").close();
  EXPECT_EQ(run.wait_code(), 4);
  const std::string text = read_text(run.log);
  EXPECT_NE(text.find("stop requested while filling: checkpoint"), std::string::npos) << text;
  EXPECT_NE(text.find("go on with `ember resume"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out / "packed_bed.h5"));
  ASSERT_FALSE(io::list_checkpoints(out).empty());
  EXPECT_TRUE(io::read_checkpoint(io::list_checkpoints(out).back()).state.filling);
  const Result r = ember("resume " + out.string());
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("filling (settling for"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("settled after"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "packed_bed.h5"));
}

// A fill killed after one of its scheduled checkpoints and resumed from it settles into the
// same bed, bit for bit, as the fill that was never stopped, and the run phase ends the same.
TEST(RunControl, ResumedFillIsBitIdentical) {
  const fs::path dir = test_folder();
  const fs::path c = write_filling_case(dir);
  const Result full = ember("run " + c.string() + " -o " + (dir / "full").string());
  ASSERT_EQ(full.code, 0) << full.output;
  const fs::path out = dir / "run";
  {
    Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
    ASSERT_TRUE(wait_for([&] { return newest_step(out) > 0; }));
    kill(run.pid, SIGKILL);
    run.wait_code();
  }
  ASSERT_TRUE(io::read_checkpoint(io::list_checkpoints(out).back()).state.filling)
      << "killed after the fill: make the fill longer";
  const Result r = ember("resume " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto bed = [](const fs::path& f) { return io::read_restart(f); };
  const io::RestartData a = bed(dir / "full" / "packed_bed.h5");
  const io::RestartData b = bed(out / "packed_bed.h5");
  EXPECT_EQ(a.info.step, b.info.step);
  EXPECT_EQ(a.particles.x[0], b.particles.x[0]);
  EXPECT_EQ(a.particles.x[1], b.particles.x[1]);
  EXPECT_EQ(a.particles.v[1], b.particles.v[1]);
  expect_same_state(io::read_checkpoint(io::list_checkpoints(dir / "full").back()),
                    io::read_checkpoint(io::list_checkpoints(out).back()));
  EXPECT_EQ(read_text(dir / "full" / "particles.pvd"), read_text(out / "particles.pvd"));
}

// A second stop signal aborts at once (exit code 130) without a checkpoint.
TEST(RunControl, SecondInterruptAborts) {
  const fs::path dir = test_folder();
  const fs::path c = long_case(dir);
  const fs::path out = dir / "run";
  Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
  ASSERT_TRUE(wait_for([&] { return newest_step(out) >= 500; }));
  // Two different signals: two of the same kind sent before the process runs would be merged
  // into one by the kernel.
  kill(run.pid, SIGTERM);
  kill(run.pid, SIGINT);
  EXPECT_EQ(run.wait_code(), 130);
  EXPECT_NE(read_text(run.log).find("second stop signal, aborting"), std::string::npos);
}

// SIGKILL at any moment (here while checkpoints are written every 20 steps, so most likely in
// the middle of one) leaves every listed checkpoint whole; the resumed run drops the snapshots
// written after the checkpoint it resumes from and the series has each snapshot once.
TEST(RunControl, KilledRunResumesFromWholeCheckpointsWithoutDuplicateRows) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 300);
  const fs::path c = write_case(dir, "killed", 100.0,
                                "output: {particles_interval: 0.001}\n"
                                "checkpoint: {interval: 1.0e-4, keep: 5}\n");
  const fs::path out = dir / "run";
  Child run = spawn("run " + c.string() + " -o " + out.string(), dir / "run.out");
  ASSERT_TRUE(wait_for([&] { return fs::exists(out / "particles/particles_000012.vtp"); }));
  kill(run.pid, SIGKILL);
  (void)run.wait_code();
  const auto all = io::list_checkpoints(out);
  ASSERT_FALSE(all.empty());
  for (const auto& p : all) EXPECT_NO_THROW((void)io::read_checkpoint(p)) << p;

  const std::int64_t from = newest_step(out);
  const double until = (static_cast<double>(from) + 1000) * 5e-6;
  const Result r = ember("resume " + out.string() + " --until " + std::to_string(until));
  ASSERT_EQ(r.code, 4) << r.output;
  const auto entries = io::PvdSeries::resume(out / "particles.pvd").entries();
  const auto expected = static_cast<std::size_t>(std::floor(until / 0.001 + 1e-9)) + 1;
  ASSERT_EQ(entries.size(), expected);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    EXPECT_NEAR(entries[k].time, 0.001 * static_cast<double>(k), 1e-12) << k;
    EXPECT_TRUE(fs::exists(out / entries[k].file)) << entries[k].file;
  }
}

// SIGKILL on the `ember` executable itself, aimed (through inotify) at the moment it writes a
// checkpoint of a coupled run (gas fields, tube statistics and all): the run is killed, resumed,
// killed again, ... at moments spread over the writing of a checkpoint's file, from the creation
// of its temporary to the rename (by the time the previous one took). After each kill every
// checkpoint listed loads, and the last `ember resume` finishes with exit code 0, with one probe
// row per probe time (none twice).
TEST(RunControl, SigkillWhileEmberWritesACheckpointResumesToTheEnd) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 300);
  // 800 steps of 5e-6 s; a checkpoint every 40 steps (4 gas steps).
  const fs::path c =
      write_case(dir, "sigkill", 0.004, coupled_gas + "checkpoint: {interval: 2.0e-4, keep: 3}\n");
  const fs::path out = dir / "run";
  fs::create_directories(out);  // an empty folder holds no run: `ember run` writes into it
  constexpr int kills = 5;
  int kills_mid_write = 0;
  std::int64_t reached = -1;
  for (int k = 0; k < kills; ++k) {
    io::test::TemporaryWatch watch(out);
    const std::string args =
        k == 0 ? "run " + c.string() + " -o " + out.string() : "resume " + out.string();
    Child run = spawn(args + " --threads 1", dir / ("run" + std::to_string(k) + ".out"));
    // Two checkpoints written whole (their file's time measured), then the kill a fraction
    // 0, 1/5, ..., 4/5 of that time into the writing of the next.
    using Clock = std::chrono::steady_clock;
    Clock::time_point created;
    std::chrono::microseconds file_time{};
    for (int renamed = 0; renamed < 2;) {
      if (watch.next()) {
        created = Clock::now();
      } else {
        file_time = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - created);
        ++renamed;
      }
    }
    while (!watch.next()) {
    }
    std::this_thread::sleep_for(file_time * k / kills);
    ASSERT_EQ(kill(run.pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(run.pid, &status, 0), run.pid);
    run.pid = -1;
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL)
        << "kill " << k << " came after the run ended:\n"
        << read_text(run.log);
    if (io::test::has_checkpoint_temporary(out)) ++kills_mid_write;

    const auto all = io::list_checkpoints(out);
    ASSERT_FALSE(all.empty()) << "kill " << k;
    for (const auto& p : all) {
      EXPECT_NO_THROW({
        const io::CheckpointData d = io::read_checkpoint(p);
        EXPECT_EQ(d.restart.extras.real.count("gas/ux"), 1U) << p;
      }) << p;
    }
    // Each run got two checkpoints further than the one it started from.
    EXPECT_GT(newest_step(out), reached) << "kill " << k;
    reached = newest_step(out);
  }
  const Result r = ember("resume " + out.string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  EXPECT_EQ(io::list_checkpoints(out).back().filename(), "checkpoint_0000000800.h5");
  EXPECT_FALSE(io::test::has_checkpoint_temporary(out));
  const std::string probes = read_text(out / "probes.csv");
  EXPECT_EQ(std::count(probes.begin(), probes.end(), '\n'), 1 + 21) << probes;
  // Kills land inside a write unless the write is done before this process wakes up (inotify)
  // and sleeps its fraction: most do on a 2-core machine; the test means something if some do.
  EXPECT_GE(kills_mid_write, 1);
  std::cout << kills_mid_write << " of " << kills
            << " kills came while ember was writing a checkpoint's file\n";
}

// A failed run: exit code 3, a message naming the particle, the time, the step and a likely
// cause, and a last checkpoint (of a state before the failure) that loads.
void expect_failure(const Result& r, const fs::path& out, const std::string& what) {
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("run failed: particle "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(what), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(step "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("likely cause"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the last good state"), std::string::npos) << r.output;
  const auto all = io::list_checkpoints(out);
  ASSERT_FALSE(all.empty());
  EXPECT_NE(r.output.find(all.back().string()), std::string::npos) << r.output;
  EXPECT_NO_THROW((void)io::read_checkpoint(all.back()));
}

// Falling particles pass a low run.max_speed (0.5 m/s after about 0.05 s of fall).
TEST(RunControl, TooFastParticleStopsTheRun) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 20, [](dem::ParticleStore2& p, std::size_t i) {
    p.x[1][i] += 0.15;  // high above the floor
    p.v[0][i] = p.v[1][i] = 0;
  });
  const fs::path c =
      write_case(dir, "fast", 1.0, "", "[{patch: inlet}, {patch: walls}]", ", max_speed: 0.5");
  const fs::path out = dir / "run";
  const Result r = ember("run " + c.string() + " -o " + out.string());
  expect_failure(r, out, "above run.max_speed = 0.5 m/s");
  // The fall passes 0.5 m/s at t = 0.051 s: the checks every 100 steps see it by t = 0.0515 s.
  const auto last = io::read_checkpoint(io::list_checkpoints(out).back());
  EXPECT_LT(last.restart.info.time, 0.0515);
  EXPECT_GT(last.restart.info.time, 0.045);
}

// A non-finite velocity in the initial state.
// A gas linear solver that cannot reach its tolerance stops the run (exit code 3) with the
// equation, the residual, the time and step, after writing the last good state, which loads.
TEST(RunControl, GasSolverFailureStopsTheRun) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 200);
  const fs::path c =
      write_case(dir, "solver", 0.002,
                 "gas:\n"
                 "  momentum_tolerance: 1.0e-300\n"  // below round-off: BiCGSTAB runs out
                 "  boundaries:\n"
                 "    - {patch: inlet, type: velocity_inlet, velocity: [0.0, 1.2]}\n"
                 "    - {patch: outlet, type: pressure_outlet}\n"
                 "    - {patch: walls, type: wall}\n"
                 "    - {patch: tube, type: wall, temperature: 373.0}\n");
  const Result r = ember("run " + c.string() + " -o " + (dir / "run").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("did not converge on the"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(at t = "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the last good state (t = 0 s, step 0)"), std::string::npos) << r.output;
  const auto checkpoints = io::list_checkpoints(dir / "run");
  ASSERT_EQ(checkpoints.size(), 1U);
  EXPECT_EQ(io::read_checkpoint(checkpoints.front()).restart.extras.real.count("gas/p"), 1U);
}

// A write the file system refuses (here a file size limit: EFBIG, the path a full disk takes
// too) stops the run with exit code 3 and a message naming the file and the cause: before the
// run phase (sh counts ulimit -f in 512-byte blocks: a 100 KB limit stops the first particle
// snapshot, 237 KB), and in it (a 300 KB limit lets the snapshots through and stops a checkpoint,
// 358 KB once the bed has settled, whose last good state then cannot be written either, which the
// message says).
TEST(RunControl, RefusedWriteStopsTheRun) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 2100);
  const fs::path c = write_case(dir, "full", 0.02,
                                "output: {particles_interval: 0.002}\n"
                                "checkpoint: {interval: 0.001, keep: 1}\n");
  const Result before =
      ember("run " + c.string() + " -o " + (dir / "before").string(), "ulimit -f 200;");
  EXPECT_EQ(before.code, 3) << before.output;
  EXPECT_NE(before.output.find("particles_000000.vtp': file too large (EFBIG)"), std::string::npos)
      << before.output;
  const Result during =
      ember("run " + c.string() + " -o " + (dir / "during").string(), "ulimit -f 600;");
  EXPECT_EQ(during.code, 3) << during.output;
  EXPECT_NE(during.output.find(".h5': file too large (EFBIG)"), std::string::npos) << during.output;
  EXPECT_NE(during.output.find("likely causes: a full disk"), std::string::npos) << during.output;
  EXPECT_NE(during.output.find("the last good state could not be written"), std::string::npos)
      << during.output;
  // The checkpoint before the refused one is whole and loads.
  const auto left = io::list_checkpoints(dir / "during");
  ASSERT_EQ(left.size(), 1U);
  EXPECT_GT(io::read_checkpoint(left.front()).restart.particles.size(), 0U);
}

TEST(RunControl, NonFiniteStateStopsTheRun) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 20, [](dem::ParticleStore2& p, std::size_t i) {
    if (i == 7) p.v[0][i] = std::numeric_limits<double>::quiet_NaN();
  });
  const fs::path c = write_case(dir, "nan", 0.01);
  const Result r = ember("run " + c.string() + " -o " + (dir / "run").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("particle 8 has a non-finite state at t = 0 s (step 0)"),
            std::string::npos)
      << r.output;
}

// Without the outlet among the walls, particles thrown upwards leave through the top.
TEST(RunControl, EscapedParticleStopsTheRun) {
  const fs::path dir = test_folder();
  write_bed(dir / "bed.h5", 30, [](dem::ParticleStore2& p, std::size_t i) {
    p.x[1][i] += 0.1;
    p.v[1][i] = 4.0;
  });
  const fs::path c = write_case(dir, "escape", 1.0, "checkpoint: {interval: 0.01}\n",
                                "[{patch: inlet}, {patch: walls}]");
  const fs::path out = dir / "run";
  const Result r = ember("run " + c.string() + " -o " + out.string());
  expect_failure(r, out, "left the domain");
}

}  // namespace
}  // namespace ember::app
