// Threads that share one evaluation's independent element work (the contact pairs'
// detections), kept for a whole run: handing work over costs well under a microsecond while
// the workers spin between evaluations, so that work of ~100 µs per evaluation can be split.
// A worker that has waited ~1 ms without work sleeps until the next hand-over.
// The work items must be independent (each writes only its own memory), so that the result
// does not depend on which thread runs which item, nor on the number of threads.
#pragma once

#include <atomic>
#include <thread>
#include <vector>

namespace mjm {

class WorkerPool {
 public:
  explicit WorkerPool(int threads);  // threads in all, the caller's included (>= 1)
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs item(context, i) for i in [0, n) on the calling thread and the workers, and returns
  // when every item has run. Not reentrant; one caller at a time.
  using Item = void (*)(void* context, int i);
  void For(int n, Item item, void* context);

 private:
  void Work();
  void RunItems();
  std::vector<std::thread> workers_;
  std::atomic<unsigned> generation_{0};  // one per For; the workers wait for it to change
  std::atomic<int> next_{0};             // the next item to take
  std::atomic<int> done_{0};             // items finished
  std::atomic<int> idle_{0};             // workers out of the current generation's items
  std::atomic<bool> stop_{false};
  int n_ = 0;  // written before generation_ is published, read after it is seen
  Item item_ = nullptr;
  void* context_ = nullptr;
};

// A Data's pointer to the pool of the run evaluating it: not copied with the Data, since a copy
// may be evaluated on another thread while the original's run uses the pool.
struct WorkerPoolRef {
  WorkerPool* pool = nullptr;
  WorkerPoolRef() = default;
  WorkerPoolRef(const WorkerPoolRef&) {}
  WorkerPoolRef& operator=(const WorkerPoolRef&) { return *this; }
};

}  // namespace mjm
