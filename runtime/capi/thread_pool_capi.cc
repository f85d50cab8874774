// The thread-pool part of the C API: the app decides how many threads its sessions use.
#include <new>

#include "runtime/capi/capi_handles.h"

using t2mx::capi::report_error;

extern "C" {

t2mx_status_code t2mx_thread_pool_create(uint32_t num_threads, t2mx_thread_pool** pool,
                                         t2mx_error* error) {
  if (pool == nullptr) return report_error(error, t2mx::StatusCode::kInvalidArgument, "pool: null");
  *pool = nullptr;
  // More threads than a headset has cores is a mistake, not a request worth honouring.
  constexpr uint32_t kMaxThreads = 256;
  if (num_threads > kMaxThreads) {
    return report_error(error, t2mx::StatusCode::kInvalidArgument,
                        "num_threads = %u, expected 0..%u", num_threads, kMaxThreads);
  }
  auto* handle = new (std::nothrow) t2mx_thread_pool(static_cast<int>(num_threads));
  if (handle == nullptr) {
    return report_error(error, t2mx::StatusCode::kOutOfMemory, "pool: handle allocation");
  }
  *pool = handle;
  return t2mx::capi::report_ok(error);
}

t2mx_status_code t2mx_thread_pool_destroy(t2mx_thread_pool* pool, t2mx_error* error) {
  return t2mx::capi::close_unless_in_use(pool, "pool", error);
}

uint32_t t2mx_thread_pool_num_threads(const t2mx_thread_pool* pool) {
  return pool ? static_cast<uint32_t>(pool->pool.num_threads()) : 0;
}

}  // extern "C"
