// Issue 5: a run killed with SIGKILL in the middle of writing a checkpoint leaves the previous
// checkpoint intact and loadable. A forked child writes checkpoints of a sizeable state in a
// loop, as `ember run` does (write_checkpoint, then prune_checkpoints); the parent kills it at
// moments spread over the time one checkpoint takes, then loads every checkpoint that
// list_checkpoints finds and checks its particles bit for bit.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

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

// Writes checkpoints of steps 1, 2, 3, ... (keeping 2) until killed. It writes -step to
// `report` when it starts writing a checkpoint and step once that checkpoint is whole.
[[noreturn]] void write_checkpoints_forever(const fs::path& folder, int report) {
  for (std::int64_t step = 1;; ++step) {
    const dem::ParticleStore<2> p = particles_of_step(step);
    const std::int64_t starting = -step;
    [[maybe_unused]] ssize_t n = ::write(report, &starting, sizeof starting);
    write_checkpoint(checkpoint_path(folder, step), p, info_of_step(step), {},
                     {.run_step = step, .snapshot_count = step});
    prune_checkpoints(folder, 2);
    n = ::write(report, &step, sizeof step);
  }
}

struct Killed {
  std::int64_t last_reported = 0;  // the newest step the child said was whole
  bool temporary_left = false;     // the kill came while a checkpoint was being written
};

// Starts the child, waits until `wait_for` checkpoints are whole and the next one has begun,
// waits `delay` more and kills it.
Killed kill_while_writing(const fs::path& folder, int wait_for, std::chrono::microseconds delay) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(pipe_fds[0]);
    write_checkpoints_forever(folder, pipe_fds[1]);
  }
  ::close(pipe_fds[1]);
  Killed k;
  // Until the child starts writing checkpoint number wait_for + 1.
  for (std::int64_t report = 0; report != -(wait_for + 1);) {
    if (::read(pipe_fds[0], &report, sizeof report) != static_cast<ssize_t>(sizeof report)) break;
    if (report > 0) k.last_reported = report;
  }
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  // Reports sent between the last read and the kill.
  for (std::int64_t step = 0; ::read(pipe_fds[0], &step, sizeof step) == sizeof step;) {
    if (step > 0) k.last_reported = step;
  }
  ::close(pipe_fds[0]);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().filename().string().starts_with(".checkpoint_")) k.temporary_left = true;
  }
  return k;
}

TEST(CheckpointKill, SigkillWhileWritingLeavesThePreviousCheckpointLoadable) {
  const fs::path folder = test::fresh_folder();
  // How long one checkpoint takes here, to spread the kills over it: the shortest of three
  // (the first pays for starting HDF5 and for cold pages).
  const dem::ParticleStore<2> timing_particles = particles_of_step(0);
  auto write_time = std::chrono::microseconds::max();
  for (int i = 0; i < 3; ++i) {
    const auto start = Clock::now();
    write_checkpoint(folder / "timing.h5", timing_particles, info_of_step(0), {}, {});
    write_time = std::min(
        write_time, std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start));
  }
  fs::remove(folder / "timing.h5");

  // At least 12 kills, and on until 8 of them came while a checkpoint was being written (a
  // busy machine can make the writes slower or faster than timed), 40 at most.
  int kills_mid_write = 0;
  constexpr int kills = 12;
  int j = 0;
  for (; j < 40 && (j < kills || kills_mid_write < 8); ++j) {
    // Moments 0, 1/12, ..., 11/12 of one write after it began; a fresh folder each time, with
    // one to three checkpoints whole before the kill.
    const auto delay = write_time * (j % kills) / kills;
    fs::remove_all(folder);
    fs::create_directories(folder);
    const Killed k = kill_while_writing(folder, 1 + j % 3, delay);
    if (k.temporary_left) ++kills_mid_write;
    ASSERT_GE(k.last_reported, 1);

    const std::vector<fs::path> found = list_checkpoints(folder);
    ASSERT_FALSE(found.empty()) << "kill " << j;
    // The newest whole checkpoint is the last one reported, or the next if it was renamed into
    // place but the kill came before its report.
    const std::int64_t newest = checkpoint_step(found.back());
    EXPECT_TRUE(newest == k.last_reported || newest == k.last_reported + 1)
        << "kill " << j << ": newest " << newest << ", last reported " << k.last_reported;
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
      EXPECT_EQ(checkpoint_step(entry.path()) >= 0, true) << entry.path() << " left after prune";
    }
  }
  // The test means something only if kills landed inside writes; seen: 7 to 10 of the first 12
  // on a 2-core machine.
  EXPECT_GE(kills_mid_write, 8) << "write time " << write_time.count() << " us";
  std::cout << kills_mid_write << " of " << j << " kills came while a checkpoint was being "
            << "written (one write: " << write_time.count() << " us)\n";
}

}  // namespace
}  // namespace ember::io
