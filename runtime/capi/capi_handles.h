// The C API's handles (runtime/include/t2mx/t2mx.h) and the helpers every part of it shares.
// A handle wraps the C++ object and counts the sessions that borrow it, so closing it while one
// exists can refuse instead of leaving a session pointing at freed memory.
#pragma once

#include <atomic>
#include <memory>

#include "platform/thread_pool.h"
#include "runtime/core/status.h"
#include "runtime/include/t2mx/t2mx.h"
#include "runtime/model/model.h"
#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"
#include "runtime/session/motion_session.h"

struct t2mx_model {
  explicit t2mx_model(t2mx::model::Model loaded) : model(std::move(loaded)) {}
  t2mx::model::Model model;
  // What sessions share, prepared at open; null (and `motion_status` says why) for a model
  // the session cannot run, which still answers the info getters.
  std::unique_ptr<t2mx::session::MotionModel> motion;
  t2mx::Status motion_status;
  std::atomic<int> sessions{0};
};

struct t2mx_rig {
  explicit t2mx_rig(t2mx::rig::Rig loaded) : rig(std::move(loaded)), rest(rig.rest_skeleton()) {}
  t2mx::rig::Rig rig;
  t2mx::motion::Skeleton rest;
  mutable std::atomic<int> sessions{0};  // sessions take a const rig
};

struct t2mx_thread_pool {
  explicit t2mx_thread_pool(int threads) : pool(threads) {}
  t2mx::platform::ThreadPool pool;
  std::atomic<int> sessions{0};
};

namespace t2mx::capi {

// Fills `error` (when not null) with the status and returns its code.
t2mx_status_code report(const Status& status, t2mx_error* error);
// report() of a success: code T2MX_OK, empty message.
t2mx_status_code report_ok(t2mx_error* error);
// report() of a new error.
t2mx_status_code report_error(t2mx_error* error, StatusCode code, const char* format, ...)
    __attribute__((format(printf, 3, 4)));
// T2MX_FAILED_PRECONDITION naming what cannot close while `sessions` > 0.
t2mx_status_code refuse_while_in_use(const std::atomic<int>& sessions, const char* what,
                                     t2mx_error* error);

// Deletes a model, rig or pool handle (null allowed), unless sessions still use it.
template <typename Handle>
t2mx_status_code close_unless_in_use(Handle* handle, const char* what, t2mx_error* error) {
  if (handle != nullptr && handle->sessions.load() > 0) {
    return refuse_while_in_use(handle->sessions, what, error);
  }
  delete handle;
  return report_ok(error);
}

}  // namespace t2mx::capi
