// Work in numbered items, handed out to whichever threads ask for it: start(n) on one thread;
// then take(work) on any number of threads at once, each running work(item) on the next item
// until none is left; then wait() on one of them for the items other threads still hold. An
// item's exception is kept (an exception may not leave an OpenMP thread) and the item still
// counts as done; wait() rethrows the first one.
// Used by the void fraction's blocks of particles and the exchange done ahead.
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>

namespace ember {

class BlockQueue {
 public:
  void start(std::size_t items) {
    items_ = items;
    failure_ = nullptr;
    done_.store(0, std::memory_order_relaxed);
    next_.store(0, std::memory_order_release);
  }

  template <class Work>
  void take(const Work& work) {
    for (;;) {
      const std::size_t item = next_.fetch_add(1, std::memory_order_acq_rel);
      if (item >= items_) return;
      try {
        work(item);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex_);
        if (!failure_) failure_ = std::current_exception();
      }
      done_.fetch_add(1, std::memory_order_acq_rel);
    }
  }

  // Until all items are done (yielding: an item is some 0.1 ms of work); then the first
  // item's exception, if any, is rethrown.
  void wait() const {
    while (done_.load(std::memory_order_acquire) < items_) std::this_thread::yield();
    if (failure_) std::rethrow_exception(failure_);
  }

 private:
  std::atomic<std::size_t> next_{0}, done_{0};
  std::size_t items_ = 0;
  std::exception_ptr failure_;
  std::mutex failure_mutex_;
};

}  // namespace ember
