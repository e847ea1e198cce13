// Issue 5: a run killed with SIGKILL in the middle of writing a checkpoint leaves the previous
// checkpoint intact and loadable. A forked child writes checkpoints of a sizeable state in a
// loop, as `ember run` does (write_checkpoint, then prune_checkpoints); the parent kills it at
// moments spread over the time the checkpoint's file is being written (from the creation of its
// temporary to the rename, seen through inotify), then loads every checkpoint that
// list_checkpoints finds and checks its particles bit for bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "checkpoint_watch.hpp"
#include "io/checkpoint.hpp"
#include "io_test_support.hpp"

namespace ember::io {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t particle_count = 50000;  // 11 arrays: a checkpoint of about 4.4 MB

// The state of step k: what the child writes and the parent expects, bit for bit.
dem::ParticleStore<2> particles_of_step(std::int64_t step) {
  dem::ParticleStore<2> p = test::sample_particles(particle_count);
  for (std::size_t i = 0; i < p.size(); ++i) p.x[0][i] += static_cast<double>(step);
  return p;
}

RestartInfo info_of_step(std::int64_t step) {
  return {static_cast<double>(step) * 1e-3, step, "kill", "name: kill\n"};
}

// Writes checkpoints of steps 1, 2, 3, ... (keeping 2) until killed.
[[noreturn]] void write_checkpoints_forever(const fs::path& folder) {
  for (std::int64_t step = 1;; ++step) {
    write_checkpoint(checkpoint_path(folder, step), particles_of_step(step), info_of_step(step), {},
                     {.run_step = step, .snapshot_count = step});
    prune_checkpoints(folder, 2);
  }
}

using test::TemporaryWatch;

struct Killed {
  bool temporary_left = false;  // the kill came while a checkpoint's file was being written
  std::chrono::microseconds file_time{};  // creation to rename of the last whole temporary
};

// Starts the child, lets `whole` checkpoints be written, and kills it `fraction` of the way
// through writing the file of the next one (by the time the previous file took).
Killed kill_while_writing(const fs::path& folder, int whole, double fraction) {
  TemporaryWatch watch(folder);
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) write_checkpoints_forever(folder);
  Killed k;
  Clock::time_point created;
  for (int renamed = 0; renamed < whole;) {
    if (watch.next()) {
      created = Clock::now();
    } else {
      k.file_time = std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - created);
      ++renamed;
    }
  }
  while (!watch.next()) {
  }
  std::this_thread::sleep_for(k.file_time * fraction);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  k.temporary_left = test::has_checkpoint_temporary(folder);
  return k;
}

TEST(CheckpointKill, SigkillWhileWritingLeavesThePreviousCheckpointLoadable) {
  const fs::path folder = test::fresh_folder();
  // At least 12 kills, and on until 8 of them came while a checkpoint's file was being written
  // (a busy machine makes one write slower or faster than the one before), 40 at most.
  int kills_mid_write = 0;
  constexpr int kills = 12;
  int j = 0;
  std::chrono::microseconds file_time{};
  for (; j < 40 && (j < kills || kills_mid_write < 8); ++j) {
    // Moments 0, 1/12, ..., 11/12 of the file's writing; a fresh folder each time, with one to
    // three checkpoints whole before the kill.
    fs::remove_all(folder);
    fs::create_directories(folder);
    const Killed k = kill_while_writing(folder, 1 + j % 3, static_cast<double>(j % kills) / kills);
    file_time = k.file_time;
    if (k.temporary_left) ++kills_mid_write;

    const std::vector<fs::path> found = list_checkpoints(folder);
    ASSERT_FALSE(found.empty()) << "kill " << j;
    // The whole checkpoints: at least the `whole` ones seen renamed, pruned to the newest two
    // (the kill may also have come after the next rename).
    EXPECT_GE(checkpoint_step(found.back()), 1 + j % 3) << "kill " << j;
    EXPECT_LE(found.size(), 3u) << "kill " << j;
    for (const fs::path& file : found) {
      const std::int64_t step = checkpoint_step(file);
      const CheckpointData d = read_checkpoint(file);  // throws if not whole
      EXPECT_EQ(d.state.run_step, step);
      EXPECT_EQ(d.restart.info.step, step);
      const dem::ParticleStore<2> expected = particles_of_step(step);
      EXPECT_EQ(d.restart.particles.x[0], expected.x[0]) << file;
      EXPECT_EQ(d.restart.particles.temperature, expected.temperature) << file;
    }
    // The killed child's temporary is never a checkpoint, and the next prune removes it.
    prune_checkpoints(folder, 3);
    for (const auto& entry : fs::directory_iterator(folder)) {
      EXPECT_GE(checkpoint_step(entry.path()), 0) << entry.path() << " left after prune";
    }
  }
  // The test means something only if kills landed inside writes; seen: 8 to 10 of the first 12
  // on a 2-core machine (the misses came just after the rename).
  EXPECT_GE(kills_mid_write, 8) << "one file write: " << file_time.count() << " us";
  std::cout << kills_mid_write << " of " << j << " kills came while a checkpoint's file was being "
            << "written (one file write: " << file_time.count() << " us)\n";
}

}  // namespace
}  // namespace ember::io
