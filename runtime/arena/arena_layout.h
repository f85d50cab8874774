// ArenaLayout: the load-time list of a session's buffers. Components add named buffers with
// their lifetimes, the layout plans them (plan_arena) and reports the total, and each session
// then gets an Arena of that size and typed Spans for the buffers — keeping callers short:
//
//   ArenaLayout layout;
//   BufferId q = layout.add_array<float>("gpt.block0.q", d_model, /*first_use=*/3, /*last_use=*/5);
//   T2MX_RETURN_IF_ERROR(layout.plan());                 // at load
//   T2MX_ASSIGN_OR_RETURN(Arena arena, layout.allocate_arena());  // per session, once
//   T2MX_ASSIGN_OR_RETURN(Span<float> q_rows, layout.span<float>(arena, q));
//
// Ownership: the layout copies buffer names, so callers may pass temporary strings. Adding and
// planning allocate (load time); after plan() the accessors (buffer, span, pointer) allocate
// nothing, so sessions may call them freely. A layout may be shared read-only by all sessions of
// one model once planned. An Arena bound by a layout does not refer back to it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "runtime/arena/arena.h"
#include "runtime/arena/memory_planner.h"
#include "runtime/core/result.h"
#include "runtime/core/status.h"

namespace t2mx {
namespace arena {

// Index of a buffer in its layout, in the order added.
using BufferId = std::size_t;

// Where one planned buffer lives. `name` points into the layout that made it.
struct PlannedBuffer {
  std::size_t offset = 0;
  std::size_t size = 0;
  std::size_t alignment = 1;
  const char* name = "";
};

class ArenaLayout {
 public:
  // Adds a buffer of `size` bytes live from first_use to last_use inclusive. Bad arguments are
  // reported by plan(), naming the buffer. Invalidates an earlier plan.
  BufferId add(const char* name, std::size_t size, std::size_t alignment, int first_use,
               int last_use);
  // `count` elements of T, aligned to max(alignof(T), kDefaultAlignment) so SIMD loads are safe.
  template <typename T>
  BufferId add_array(const char* name, std::size_t count, int first_use, int last_use);

  // Default alignment of add_array buffers: a cache line.
  static constexpr std::size_t kDefaultAlignment = 64;

  // Plans every buffer added so far. Errors are plan_arena's, or a size that overflowed in
  // add_array (kInvalidArgument naming the buffer).
  Status plan();
  bool is_planned() const { return planned_; }

  // Only meaningful after plan().
  const ArenaPlanSummary& summary() const { return summary_; }
  // Bytes of the planned region (summary().total_bytes).
  std::size_t required_bytes() const { return summary_.total_bytes; }
  // The base alignment an arena needs: max(Arena::kBaseAlignment, largest request alignment).
  std::size_t required_alignment() const;
  std::size_t buffer_count() const { return entries_.size(); }
  // The buffer `id` (which must be < buffer_count()) with its planned offset.
  PlannedBuffer buffer(BufferId id) const;

  // An owning arena of required_bytes() + persistent_bytes with the planned region reserved.
  // kFailedPrecondition before plan().
  Result<Arena> allocate_arena(std::size_t persistent_bytes = 0) const;
  // A borrowing arena over the caller's buffer, which must hold at least required_bytes() and be
  // aligned to required_alignment() (kInvalidArgument naming buffer_bytes / buffer otherwise).
  Result<Arena> wrap_arena(void* buffer, std::size_t buffer_bytes) const;

  // The memory of buffer `id` in `arena` (kOutOfRange if the arena was not made for this plan,
  // kInvalidArgument if id is unknown). Allocates nothing.
  Result<void*> pointer(const Arena& arena, BufferId id) const;
  // Buffer `id` as elements of T: its size must be a whole number of T (kInvalidArgument).
  template <typename T>
  Result<Span<T>> span(const Arena& arena, BufferId id) const;

 private:
  struct Entry {
    std::string name;
    BufferRequest request;
    bool size_overflowed = false;
  };
  Status check_id(BufferId id) const;

  std::vector<Entry> entries_;
  std::vector<std::size_t> offsets_;
  ArenaPlanSummary summary_;
  bool planned_ = false;
};

template <typename T>
BufferId ArenaLayout::add_array(const char* name, std::size_t count, int first_use, int last_use) {
  const std::size_t alignment = alignof(T) > kDefaultAlignment ? alignof(T) : kDefaultAlignment;
  const bool overflow = count > SIZE_MAX / sizeof(T);
  const BufferId id = add(name, overflow ? 0 : count * sizeof(T), alignment, first_use, last_use);
  entries_[id].size_overflowed = overflow;
  return id;
}

template <typename T>
Result<Span<T>> ArenaLayout::span(const Arena& arena, BufferId id) const {
  T2MX_RETURN_IF_ERROR(check_id(id));
  const PlannedBuffer b = buffer(id);
  if (b.size % sizeof(T) != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "buffer '%s' of %zu bytes is not a whole number of %zu-byte elements",
                         b.name, b.size, sizeof(T));
  }
  return arena.planned_span<T>(b.offset, b.size / sizeof(T), b.name);
}

}  // namespace arena
}  // namespace t2mx
