// BlockQueue: every item is run exactly once whichever threads take them, and an item's
// exception reaches wait() after all the other items are done.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/block_queue.hpp"

namespace ember {
namespace {

TEST(BlockQueue, EachItemRunsOnceOnWhicheverThreadTakesIt) {
  BlockQueue queue;
  for (std::size_t items : {std::size_t{0}, std::size_t{1}, std::size_t{997}}) {
    std::vector<std::atomic<int>> runs(items);
    queue.start(items);
    const auto work = [&] { queue.take([&](std::size_t i) { runs[i].fetch_add(1); }); };
    std::thread a(work), b(work);
    work();
    a.join();
    b.join();
    queue.wait();
    for (std::size_t i = 0; i < items; ++i) EXPECT_EQ(runs[i].load(), 1) << i;
  }
}

TEST(BlockQueue, AnItemsExceptionComesOutOfWaitAfterTheOthersAreDone) {
  BlockQueue queue;
  std::atomic<int> done{0};
  queue.start(50);
  const auto work = [&] {
    queue.take([&](std::size_t i) {
      if (i == 7) throw std::runtime_error("item 7");
      done.fetch_add(1);
    });
  };
  std::thread a(work);
  work();
  a.join();
  EXPECT_THROW(queue.wait(), std::runtime_error);
  EXPECT_EQ(done.load(), 49);
  queue.start(3);  // a new start forgets the failure
  queue.take([](std::size_t) {});
  EXPECT_NO_THROW(queue.wait());
}

}  // namespace
}  // namespace ember
