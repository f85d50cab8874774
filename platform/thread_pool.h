// ThreadPool: the one pool of worker threads of the runtime. It wraps pthreadpool, so the
// XNNPACK operators and t2mx's own kernels share the same threads, and it counts every
// parallel region it is asked to run (at one row per token each dispatch costs a few
// microseconds, so the benchmark and the profiler report dispatches per product).
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>

#include <pthreadpool.h>

namespace t2mx::platform {

class ThreadPool {
 public:
  // Starts num_threads - 1 workers; the calling thread is the last worker, as in
  // pthreadpool. num_threads <= 1 (or a failure of the OS to start threads) gives a pool
  // that runs every region on the calling thread; num_threads() then says 1.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int num_threads() const { return num_threads_; }

  // Runs body(begin, end) over [0, count) split into tiles of `tile` items (the last tile
  // may be shorter), the tiles spread over the threads; returns when all are done. No heap
  // allocation. `body` must not call parallel_for on the same pool. Counts one dispatch.
  template <typename Body>
  void parallel_for(std::size_t count, std::size_t tile, const Body& body) {
    if (count == 0) return;
    if (tile == 0) tile = 1;
    dispatches_.fetch_add(1, std::memory_order_relaxed);
    if (pool_ == nullptr || count <= tile) {
      for (std::size_t begin = 0; begin < count; begin += tile) {
        body(begin, begin + tile < count ? begin + tile : count);
      }
      return;
    }
    run_tiles(count, tile, &call_body<Body>, const_cast<void*>(static_cast<const void*>(&body)));
  }

  // Splits [0, count) into one contiguous range per thread (rounded to multiples of
  // `granule`), which keeps each thread's memory stream sequential.
  template <typename Body>
  void parallel_for_per_thread(std::size_t count, std::size_t granule, const Body& body) {
    if (granule == 0) granule = 1;
    const std::size_t granules = (count + granule - 1) / granule;
    const std::size_t per_thread = (granules + static_cast<std::size_t>(num_threads_) - 1) /
                                   static_cast<std::size_t>(num_threads_);
    parallel_for(count, per_thread * granule, body);
  }

  // The pthreadpool handle to pass to XNNPACK; null for a single-threaded pool (XNNPACK
  // then runs on the calling thread). Owned by this pool.
  pthreadpool_t pthreadpool() const { return pool_; }

  // Parallel regions run so far: parallel_for calls plus note_external_dispatch calls.
  std::uint64_t dispatch_count() const { return dispatches_.load(std::memory_order_relaxed); }
  // For code that hands pthreadpool() to a library which parallelizes once per call
  // (an XNNPACK operator run), so the count stays complete.
  void note_external_dispatch() { dispatches_.fetch_add(1, std::memory_order_relaxed); }

 private:
  using TileFunction = void (*)(void* context, std::size_t begin, std::size_t size);
  template <typename Body>
  static void call_body(void* context, std::size_t begin, std::size_t size) {
    (*static_cast<const Body*>(context))(begin, begin + size);
  }
  void run_tiles(std::size_t count, std::size_t tile, TileFunction function, void* context);

  pthreadpool_t pool_ = nullptr;
  int num_threads_ = 1;
  std::atomic<std::uint64_t> dispatches_{0};
};

}  // namespace t2mx::platform
