// Helpers of the end-to-end tests that run the `ember` executable: a fresh folder per test,
// running ember in the foreground or the background, waiting, and comparing checkpoints.
#pragma once

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

#include "io/checkpoint.hpp"

extern char** environ;

namespace ember::app::test {

namespace fs = std::filesystem;

// A new empty folder named after the running test.
inline fs::path test_folder() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::temp_directory_path() / (std::string("ember_run_control_") +
                                                    info->test_suite_name() + "_" + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int code = -1;
  std::string output;
};

inline std::string fmt_log_name() {
  return "ember_run_control_" + std::to_string(::getpid()) + ".log";
}

// Runs `ember args` through the shell, output (stdout and stderr) captured.
inline Result ember(const std::string& args, const std::string& env = "") {
  const fs::path log = fs::temp_directory_path() / fmt_log_name();
  const std::string cmd =
      env + " " + std::string(EMBER_EXECUTABLE) + " " + args + " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_text(log);
  return r;
}

// An ember process in the background, its output in `log`; killed if the test ends first.
struct Child {
  pid_t pid = -1;
  fs::path log;
  Child() = default;
  Child(Child&& o) noexcept : pid(std::exchange(o.pid, -1)), log(std::move(o.log)) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  Child& operator=(Child&&) = delete;
  ~Child() {
    if (pid > 0) {
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
    }
  }
  int wait_code() {
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};
inline Child spawn(const std::string& args, const fs::path& log, const std::string& env = "") {
  const std::string cmd = "exec env " + env + " " + std::string(EMBER_EXECUTABLE) + " " + args +
                          " > " + log.string() + " 2>&1";
  Child c;
  c.log = log;
  const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
  EXPECT_EQ(posix_spawn(&c.pid, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  return c;
}

// Waits up to `seconds` for `ready`.
template <typename Ready>
bool wait_for_seconds(double seconds, Ready ready) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return ready();
}
// Waits up to 20 s for `ready`.
template <typename Ready>
bool wait_for(Ready ready) {
  return wait_for_seconds(20, ready);
}

// The step of the newest checkpoint, from its name (checkpoint_<step>.h5): the file may be
// pruned by the running process before it could be read.
inline std::int64_t newest_step(const fs::path& dir) {
  const auto all = io::list_checkpoints(dir);
  return all.empty() ? -1 : std::stoll(all.back().stem().string().substr(11));
}

inline void expect_same_state(const io::CheckpointData& a, const io::CheckpointData& b) {
  const auto& p = a.restart.particles;
  const auto& q = b.restart.particles;
  EXPECT_EQ(a.restart.info.step, b.restart.info.step);
  EXPECT_EQ(a.restart.info.time, b.restart.info.time);
  EXPECT_EQ(p.id, q.id);
  EXPECT_EQ(p.x[0], q.x[0]);
  EXPECT_EQ(p.x[1], q.x[1]);
  EXPECT_EQ(p.v[0], q.v[0]);
  EXPECT_EQ(p.v[1], q.v[1]);
  EXPECT_EQ(p.omega, q.omega);
  EXPECT_EQ(p.temperature, q.temperature);
  EXPECT_EQ(a.restart.extras, b.restart.extras);  // contacts, loads, run control
  EXPECT_EQ(a.state, b.state);
}

}  // namespace ember::app::test
