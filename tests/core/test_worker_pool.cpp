// The worker pool (mjm/core/worker_pool.hpp) runs every item of every hand-over exactly once,
// on the caller and the workers, across many hand-overs in a row and after its workers slept.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "mjm/core/worker_pool.hpp"

namespace {

struct Count {
  std::vector<std::atomic<int>>* hits;
  std::atomic<int>* off_caller;  // items run on another thread than the caller's
  std::thread::id caller;
  static void Item(void* self, int i) {
    auto* c = static_cast<Count*>(self);
    (*c->hits)[i].fetch_add(1, std::memory_order_relaxed);
    if (std::this_thread::get_id() != c->caller) c->off_caller->fetch_add(1);
    volatile double x = 0;  // a few hundred nanoseconds of work, as a small contact pair takes
    for (int k = 0; k < 200; ++k) x = x + k;
  }
};

}  // namespace

TEST(WorkerPool, EveryItemRunsOnceInEveryHandOver) {
  for (const int threads : {1, 2, 3}) {
    mjm::WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    std::atomic<int> off{0};
    const int rounds = 2000;
    for (const int n : {1, 2, 17}) {
      std::vector<std::atomic<int>> hits(n);
      Count c{&hits, &off, std::this_thread::get_id()};
      for (int r = 0; r < rounds; ++r) {
        pool.For(n, &Count::Item, &c);
        if (r == rounds / 2) std::this_thread::sleep_for(std::chrono::milliseconds(20));  // sleep
      }
      for (int i = 0; i < n; ++i)
        EXPECT_EQ(hits[i].load(), rounds) << threads << " " << n << " " << i;
    }
    if (threads == 1)
      EXPECT_EQ(off.load(), 0);  // no worker: everything on the caller
    else
      EXPECT_GT(off.load(), 0);  // the workers took a share
  }
}
