#include "mjm/core/worker_pool.hpp"

#include <chrono>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace mjm {

namespace {
inline void Pause() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#else
  std::this_thread::yield();
#endif
}
// A waiting thread pauses this many times, then yields its core (another thread of the pool
// may be waiting for it when the cores are shared), and a worker sleeps after ~1 ms without
// work.
constexpr int kPauses = 2000;
constexpr auto kSleepAfter = std::chrono::milliseconds(1);
inline void Backoff(int& k) {
  if (++k < kPauses)
    Pause();
  else
    std::this_thread::yield();
}
}  // namespace

WorkerPool::WorkerPool(int threads) {
  for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { Work(); });
}

WorkerPool::~WorkerPool() {
  stop_.store(true, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::RunItems() {
  for (int i; (i = next_.fetch_add(1, std::memory_order_relaxed)) < n_;) {
    item_(context_, i);
    done_.fetch_add(1, std::memory_order_release);
  }
}

void WorkerPool::Work() {
  unsigned seen = 0;
  for (;;) {
    unsigned g = generation_.load(std::memory_order_acquire);
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; g == seen; g = generation_.load(std::memory_order_acquire)) {
      Backoff(k);
      if (k >= kPauses && (k & 63) == 0 && std::chrono::steady_clock::now() - t0 > kSleepAfter)
        break;
    }
    if (g == seen) {
      generation_.wait(seen, std::memory_order_acquire);
      continue;
    }
    seen = g;
    if (stop_.load(std::memory_order_relaxed)) return;
    RunItems();
    idle_.fetch_add(1, std::memory_order_release);
  }
}

void WorkerPool::For(int n, Item item, void* context) {
  if (workers_.empty() || n < 2) {
    for (int i = 0; i < n; ++i) item(context, i);
    return;
  }
  n_ = n, item_ = item, context_ = context;
  next_.store(0, std::memory_order_relaxed);
  done_.store(0, std::memory_order_relaxed);
  idle_.store(0, std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);  // publishes the job
  generation_.notify_all();
  RunItems();
  // every item done, and every worker out of the loop (none still reading n_ or next_)
  const int workers = static_cast<int>(workers_.size());
  for (int k = 0; done_.load(std::memory_order_acquire) < n ||
                  idle_.load(std::memory_order_acquire) < workers;)
    Backoff(k);
}

}  // namespace mjm
