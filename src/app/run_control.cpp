#include "app/run_control.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <system_error>

namespace ember::app {
namespace {

std::atomic<int> stop_signals{0};
std::atomic<bool> save_signal{false};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free);

extern "C" void on_stop_signal(int) {
  if (stop_signals.fetch_add(1) >= 1) {
    constexpr char msg[] = "\nember: second stop signal, aborting without a checkpoint\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(exit_aborted);
  }
}

extern "C" void on_save_signal(int) { save_signal.store(true); }

struct sigaction install(int signal, void (*handler)(int)) {
  struct sigaction action {
  }, previous{};
  action.sa_handler = handler;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(signal, &action, &previous);
  return previous;
}

struct sigaction previous_int, previous_term, previous_usr1;

bool take_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return false;
  std::filesystem::remove(file, ec);
  return true;
}

}  // namespace

RunControl::RunControl(std::filesystem::path folder) : folder_(std::move(folder)) {
  (void)take_file(folder_ / "stop");
  (void)take_file(folder_ / "save_state");
  stop_signals.store(0);
  save_signal.store(false);
  previous_int = install(SIGINT, on_stop_signal);
  previous_term = install(SIGTERM, on_stop_signal);
  previous_usr1 = install(SIGUSR1, on_save_signal);
}

RunControl::~RunControl() {
  sigaction(SIGINT, &previous_int, nullptr);
  sigaction(SIGTERM, &previous_term, nullptr);
  sigaction(SIGUSR1, &previous_usr1, nullptr);
}

Request RunControl::poll(bool check_files) {
  bool stop = stop_signals.load(std::memory_order_relaxed) > 0;
  bool save = save_signal.exchange(false, std::memory_order_relaxed);
  if (check_files) {
    stop = take_file(folder_ / "stop") || stop;
    save = take_file(folder_ / "save_state") || save;
  }
  if (stop) return Request::stop;
  return save ? Request::save_state : Request::none;
}

}  // namespace ember::app
