// Checkpoint files (io/checkpoint.hpp): the run-control state round-trips exactly beside the
// particles, names sort by step, pruning keeps the newest, and what is not a whole checkpoint of
// this version is refused with a message naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

namespace fs = std::filesystem;

CheckpointState sample_state() {
  return {.run_step = 123456,
          .snapshot_count = 17,
          .run_start_time = 1.0 / 3.0,
          .next_snapshot_time = 0.7000000000000001,
          .settle_time = 0.1 + 0.2,
          .settle_mean_kinetic_energy = 1.9e-11 / 3};
}

std::string message_of(const fs::path& p) {
  try {
    (void)read_checkpoint(p);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Checkpoint, RoundTripsStateAndParticlesExactly) {
  const fs::path dir = test::fresh_folder();
  const auto p = test::sample_particles(25);
  RestartExtras extras;
  extras.real["loads/force_x"] = std::vector<double>(25, 1.0 / 7.0);
  extras.integer["contacts/pair_first"] = {1, 2, 3};
  const RestartInfo info{0.123456789, 24680, "quick", "name: quick\n"};
  const fs::path file = checkpoint_path(dir, info.step);
  EXPECT_EQ(file.filename(), "checkpoint_0000024680.h5");
  write_checkpoint(file, p, info, extras, sample_state());

  const CheckpointData d = read_checkpoint(file);
  EXPECT_EQ(d.state, sample_state());
  EXPECT_EQ(d.restart.info.time, info.time);
  EXPECT_EQ(d.restart.info.step, info.step);
  EXPECT_EQ(d.restart.info.case_text, info.case_text);
  EXPECT_EQ(d.restart.particles.x[0], p.x[0]);
  EXPECT_EQ(d.restart.particles.v[1], p.v[1]);
  EXPECT_EQ(d.restart.extras.real.at("loads/force_x"), extras.real.at("loads/force_x"));
  EXPECT_EQ(d.restart.extras.integer.at("contacts/pair_first"),
            extras.integer.at("contacts/pair_first"));
  EXPECT_EQ(d.restart.extras.integer.at("run_control/checkpoint_version"),
            std::vector<std::int64_t>{checkpoint_format_version});
}

TEST(Checkpoint, ListsByStepAndPrunesTheOldest) {
  const fs::path dir = test::fresh_folder();
  const auto p = test::sample_particles(3);
  for (const std::int64_t step : {900, 10000, 20, 5000}) {
    write_checkpoint(checkpoint_path(dir, step), p, {0.0, step, "c", ""}, {}, {});
  }
  // Neither a temporary of the atomic writer nor another file counts.
  std::ofstream(dir / ".checkpoint_0000099999.h5.tmp123") << "partial";
  std::ofstream(dir / "checkpoint_notes.h5") << "x";
  std::ofstream(dir / "packed_bed.h5") << "x";
  auto all = list_checkpoints(dir);
  ASSERT_EQ(all.size(), 4U);
  EXPECT_EQ(all.front().filename(), "checkpoint_0000000020.h5");
  EXPECT_EQ(all.back().filename(), "checkpoint_0000010000.h5");
  prune_checkpoints(dir, 2);
  all = list_checkpoints(dir);
  ASSERT_EQ(all.size(), 2U);
  EXPECT_EQ(all[0].filename(), "checkpoint_0000005000.h5");
  EXPECT_EQ(all[1].filename(), "checkpoint_0000010000.h5");
  EXPECT_TRUE(list_checkpoints(dir / "missing").empty());
  EXPECT_EQ(checkpoint_step(all[1]), 10000);
  EXPECT_EQ(checkpoint_step(dir / "packed_bed.h5"), -1);
  EXPECT_EQ(checkpoint_step(dir / "checkpoint_12x.h5"), -1);
}

TEST(Checkpoint, RefusesPlainRestartTruncatedAndOtherVersions) {
  const fs::path dir = test::fresh_folder();
  const auto p = test::sample_particles(40);
  const fs::path plain = dir / "packed_bed.h5";
  write_restart(plain, p, {0.0, 0, "c", ""});
  EXPECT_EQ(message_of(plain),
            plain.string() +
                ": dataset /run_control/checkpoint_version is missing: not an ember checkpoint, "
                "or a damaged one (a packed-bed restart file is read with restart.read in the "
                "case, not resumed)");

  const fs::path good = checkpoint_path(dir, 7);
  write_checkpoint(good, p, {0.0, 7, "c", ""}, {}, sample_state());
  const std::string bytes = test::read_bytes(good);
  for (const std::size_t keep : {bytes.size() / 2, std::size_t{100}, std::size_t{0}}) {
    const fs::path cut = dir / ("cut_" + std::to_string(keep) + ".h5");
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, keep);
    EXPECT_NE(message_of(cut).find(cut.string() + ": not a readable ember restart file"),
              std::string::npos)
        << message_of(cut);
  }

  const fs::path newer = checkpoint_path(dir, 8);
  RestartExtras extras;
  write_checkpoint(newer, p, {0.0, 8, "c", ""}, extras, sample_state());
  {
    Hdf5File f = Hdf5File::open(newer, true);
    f.remove("/run_control/checkpoint_version");
    f.write_array("/run_control/checkpoint_version", std::vector<std::int64_t>{99});
  }
  EXPECT_EQ(message_of(newer), newer.string() +
                                   ": checkpoint_version 99 is not supported (this ember reads "
                                   "version 1)");
}

}  // namespace
}  // namespace ember::io
