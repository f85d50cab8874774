// XNNPACK's memory, routed into arenas. XNNPACK takes one allocator for the whole process (at
// xnn_initialize), and its operators own their packed weights and buffers. t2mx installs the
// allocator below: while an XnnpackArenaScope is open on a thread, everything XNNPACK allocates
// on that thread comes from the scope's region, a bump allocator in memory the caller planned
// (a session's arena), so a session's XNNPACK operators are counted in its plan and creating
// them touches no heap. Outside a scope XNNPACK's memory is the heap's, as before.
//
// Freeing region memory is a no-op (the region goes with its arena), so an operator made in a
// scope needs no xnn_delete_operator: dropping the arena drops it whole. Running an operator
// (xnn_run_operator) allocates nothing; setting one up for a new input size may, which is why
// per-session operators are set up once, inside the scope.
//
// A scope with a null region measures instead: the blocks come from the heap but are tallied as
// the region would lay them out, so plan_bytes() of a probe is exactly the region a later scope
// needs for the same operators (XNNPACK allocates the same blocks for the same shapes).
#pragma once

#include <cstddef>

#include "runtime/core/status.h"

namespace t2mx::kernels::xnnpack {

class XnnpackArenaScope {
 public:
  // region: 64-byte aligned, `bytes` long, or null to measure.
  XnnpackArenaScope(void* region, std::size_t bytes);
  ~XnnpackArenaScope();
  XnnpackArenaScope(const XnnpackArenaScope&) = delete;
  XnnpackArenaScope& operator=(const XnnpackArenaScope&) = delete;

  // Bytes of the region taken (or, measuring, that it would take) so far.
  std::size_t plan_bytes() const { return used_; }
  // A request did not fit the region (XNNPACK then reports out of memory).
  bool exhausted() const { return exhausted_; }

 private:
  friend struct RoutingAllocator;
  unsigned char* region_;
  std::size_t capacity_;
  std::size_t used_ = 0;
  bool exhausted_ = false;
  XnnpackArenaScope* outer_;
};

// Calls xnn_initialize once per process with the routing allocator and checks that it is the
// one XNNPACK uses (another library may have initialised XNNPACK first with its own).
// kFailedPrecondition when XNNPACK cannot run on this CPU.
Status initialize_xnnpack();
// Whether XNNPACK's memory goes through XnnpackArenaScope (initialize_xnnpack() succeeded and
// our allocator is the installed one). Operators that must live in an arena need it.
Status require_routed_xnnpack_memory();

}  // namespace t2mx::kernels::xnnpack
