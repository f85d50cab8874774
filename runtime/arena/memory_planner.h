// The arena planner: turns buffers with a size, an alignment and a lifetime into offsets inside
// one block, greedy by size as TensorFlow Lite Micro's GreedyMemoryPlanner does, and reports how
// close the block came to the smallest it could possibly be.
#pragma once

#include <cstddef>

#include "runtime/core/status.h"

namespace t2mx {
namespace arena {

// The largest alignment a request may ask for. Arenas align their base to at least
// Arena::kBaseAlignment (64); a plan that needs more says so in ArenaPlanSummary.
constexpr std::size_t kMaxRequestAlignment = 4096;

// One buffer a session needs. Lifetimes are in abstract "use" steps (e.g. the position of the
// operator in one walk of the model): the buffer is live from first_use to last_use inclusive,
// and two buffers whose lifetimes share a step must not share a byte.
struct BufferRequest {
  std::size_t size = 0;       // bytes; 0 is allowed and takes no room
  std::size_t alignment = 1;  // a power of two, at most kMaxRequestAlignment
  int first_use = 0;
  int last_use = 0;  // >= first_use
  // For error messages only; may be null. Borrowed: must outlive the plan_arena call.
  const char* name = nullptr;
};

struct ArenaPlanSummary {
  std::size_t buffer_count = 0;
  // Bytes the block must have: the largest end offset (0 when nothing is planned).
  std::size_t total_bytes = 0;
  // The largest number of bytes live at one step. No plan can be smaller.
  std::size_t lower_bound_bytes = 0;
  // lower_bound_bytes / total_bytes (1 when total_bytes is 0): 1 means the plan is optimal.
  double efficiency = 1.0;
  // The largest alignment any request asked for: the block's base must be aligned to this.
  std::size_t max_alignment = 1;
};

// Scratch bytes plan_arena_with_scratch needs for `count` requests.
std::size_t plan_arena_scratch_bytes(std::size_t count);

// Plans `count` requests: offsets_out[i] receives the offset of requests[i] (a multiple of its
// alignment); `summary` (may be null) receives the totals. Deterministic: equal inputs give equal
// plans. Errors (kInvalidArgument, naming the request by index and name): a null array with a
// nonzero count, an alignment that is not a power of two or exceeds kMaxRequestAlignment,
// first_use > last_use, a size so large that the block's end would overflow size_t.
// Works in `scratch` (caller-owned, at least plan_arena_scratch_bytes(count) bytes, aligned for
// std::size_t) and never touches the heap. Cost O(n^2 log n): it runs at load, not per step.
Status plan_arena_with_scratch(const BufferRequest* requests, std::size_t count,
                               std::size_t* offsets_out, ArenaPlanSummary* summary, void* scratch,
                               std::size_t scratch_bytes);

// As plan_arena_with_scratch, with scratch taken from the heap for the duration of the call
// (kOutOfMemory if that fails). For load-time callers that do not care about the heap.
Status plan_arena(const BufferRequest* requests, std::size_t count, std::size_t* offsets_out,
                  ArenaPlanSummary* summary);

}  // namespace arena
}  // namespace t2mx
