// Watching a folder for the temporaries of checkpoints (".checkpoint_<step>.h5.tmp<pid>", see
// atomic_temporary_path) through inotify, to aim a SIGKILL at the moment a checkpoint's file is
// being written: shared by the io library's kill test (test_checkpoint_kill.cpp) and the one on
// the ember executable (tests/app/run_control_tests.cpp).
#pragma once

#include <sys/inotify.h>
#include <unistd.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace ember::io::test {

inline bool is_checkpoint_temporary(const std::string& name) {
  return name.starts_with(".checkpoint_");
}

// The folder's checkpoint temporaries appearing (IN_CREATE) and renamed away (IN_MOVED_FROM).
class TemporaryWatch {
 public:
  explicit TemporaryWatch(const std::filesystem::path& folder) : fd_(::inotify_init1(IN_CLOEXEC)) {
    if (fd_ < 0 || ::inotify_add_watch(fd_, folder.c_str(), IN_CREATE | IN_MOVED_FROM) < 0) {
      throw std::runtime_error("inotify failed");
    }
  }
  ~TemporaryWatch() { ::close(fd_); }
  TemporaryWatch(const TemporaryWatch&) = delete;
  TemporaryWatch& operator=(const TemporaryWatch&) = delete;

  // Blocks until a temporary is created (true) or renamed (false).
  bool next() {
    for (;;) {
      if (pending_.empty()) {
        alignas(inotify_event) char buffer[8192];
        const ssize_t n = ::read(fd_, buffer, sizeof buffer);
        if (n <= 0) throw std::runtime_error("inotify read failed");
        for (ssize_t at = 0; at < n;) {
          const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
          if (e->len > 0 && is_checkpoint_temporary(e->name)) {
            pending_.push_back((e->mask & IN_CREATE) != 0);
          }
          at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
        }
      }
      if (!pending_.empty()) {
        const bool created = pending_.front();
        pending_.erase(pending_.begin());
        return created;
      }
    }
  }

 private:
  int fd_;
  std::vector<bool> pending_;
};

// Whether `folder` holds a checkpoint temporary (a write was cut short).
inline bool has_checkpoint_temporary(const std::filesystem::path& folder) {
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (is_checkpoint_temporary(entry.path().filename().string())) return true;
  }
  return false;
}

}  // namespace ember::io::test
