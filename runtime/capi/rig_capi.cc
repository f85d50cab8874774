// The rig part of the C API: open / close a .t2mxrig (runtime/rig), shared by sessions.
#include <new>

#include "runtime/capi/capi_handles.h"

using t2mx::capi::report;
using t2mx::capi::report_error;

extern "C" {

t2mx_status_code t2mx_rig_open(const char* path, t2mx_rig** rig, t2mx_error* error) {
  if (rig == nullptr) return report_error(error, t2mx::StatusCode::kInvalidArgument, "rig: null");
  *rig = nullptr;
  if (path == nullptr) return report_error(error, t2mx::StatusCode::kInvalidArgument, "path: null");
  t2mx::Result<t2mx::rig::Rig> loaded = t2mx::rig::Rig::open(path);
  if (!loaded.ok()) return report(loaded.status(), error);
  auto* handle = new (std::nothrow) t2mx_rig(std::move(loaded).value());
  if (handle == nullptr) {
    return report_error(error, t2mx::StatusCode::kOutOfMemory, "rig: handle allocation");
  }
  *rig = handle;
  return t2mx::capi::report_ok(error);
}

t2mx_status_code t2mx_rig_close(t2mx_rig* rig, t2mx_error* error) {
  return t2mx::capi::close_unless_in_use(rig, "rig", error);
}

uint32_t t2mx_rig_num_vertices(const t2mx_rig* rig) {
  return rig ? rig->rig.num_vertices() : 0;
}

}  // extern "C"
