// ThreadPool over pthreadpool (see thread_pool.h).
#include "platform/thread_pool.h"

namespace t2mx::platform {

ThreadPool::ThreadPool(int num_threads) {
  if (num_threads > 1) {
    pool_ = pthreadpool_create(static_cast<std::size_t>(num_threads));
    if (pool_ != nullptr) {
      num_threads_ = static_cast<int>(pthreadpool_get_threads_count(pool_));
    }
  }
}

ThreadPool::~ThreadPool() {
  if (pool_ != nullptr) pthreadpool_destroy(pool_);
}

void ThreadPool::run_tiles(std::size_t count, std::size_t tile, TileFunction function,
                           void* context) {
  pthreadpool_parallelize_1d_tile_1d(pool_, function, context, count, tile, /*flags=*/0);
}

}  // namespace t2mx::platform
