// Arena: the one block of memory a session works in. Either the caller's buffer (borrowed) or
// exactly one allocation made at creation (owned); nothing is allocated after that. The block
// has two regions, as TFLite Micro's arena does: the planned region at the head, where buffers
// live at offsets chosen by plan_arena (they may share bytes across lifetimes), and a persistent
// region bumped down from the tail for things that live as long as the arena. Running out of
// either is a Status with code kArenaExhausted, naming what asked and how much was left.
//
// Ownership: an owning Arena frees its block in its destructor; a borrowing Arena frees nothing,
// and the caller's buffer must outlive it and every pointer or Span taken from it. Pointers stay
// valid across moves of the Arena (the block itself never moves). Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>

#include "runtime/arena/span.h"
#include "runtime/core/result.h"
#include "runtime/core/status.h"

namespace t2mx {
namespace arena {

class Arena {
 public:
  // Every arena's base is aligned to at least this (a cache line; what XNNPACK and the
  // flatbuffers weights use).
  static constexpr std::size_t kBaseAlignment = 64;

  // Allocates exactly `capacity` bytes once, with the base aligned to `base_alignment` (a power
  // of two, at least kBaseAlignment). kOutOfMemory if the allocation fails. A capacity of 0
  // allocates nothing.
  static Result<Arena> allocate(std::size_t capacity, std::size_t base_alignment = kBaseAlignment);
  // Borrows `capacity` bytes at `buffer`, which must be aligned to `base_alignment`
  // (kInvalidArgument naming "buffer" otherwise) and outlive the arena.
  static Result<Arena> wrap(void* buffer, std::size_t capacity,
                            std::size_t base_alignment = kBaseAlignment);

  // An empty arena (capacity 0), e.g. before assignment from a Result.
  Arena() = default;
  Arena(Arena&& other) noexcept;
  Arena& operator=(Arena&& other) noexcept;
  Arena(const Arena&) = delete;
  Arena& operator=(const Arena&) = delete;
  ~Arena();

  // Sets the planned region to the first `bytes` bytes (the plan's total). It may be set again
  // (e.g. for a new plan), but must not reach into persistent allocations: kArenaExhausted.
  // `what` names the plan in the error.
  Status reserve_planned(std::size_t bytes, const char* what);

  // The planned buffer at [offset, offset + size), which must lie inside the planned region
  // (kOutOfRange naming `what` otherwise). Allocates nothing.
  Result<void*> planned(std::size_t offset, std::size_t size, const char* what) const;
  // As planned(), typed: `count` elements of T; the address must be aligned for T.
  template <typename T>
  Result<Span<T>> planned_span(std::size_t offset, std::size_t count, const char* what) const;

  // Takes `size` bytes aligned to `alignment` (a power of two) from the tail; they stay until
  // the arena dies. kArenaExhausted naming `what`, the size and the bytes left if they do not fit.
  Result<void*> allocate_persistent(std::size_t size, std::size_t alignment, const char* what);
  template <typename T>
  Result<Span<T>> allocate_persistent_span(std::size_t count, const char* what);

  std::uint8_t* base() const { return base_; }
  std::size_t capacity() const { return capacity_; }
  std::size_t base_alignment() const { return base_alignment_; }
  std::size_t planned_bytes() const { return planned_bytes_; }
  std::size_t persistent_bytes() const { return capacity_ - tail_; }
  // Bytes in use: the planned region plus the persistent region (with its alignment padding).
  std::size_t used_bytes() const { return planned_bytes_ + persistent_bytes(); }
  // Bytes between the planned region and the persistent region.
  std::size_t free_bytes() const { return tail_ - planned_bytes_; }
  bool owns_memory() const { return owned_; }

 private:
  Arena(std::uint8_t* base, std::size_t capacity, std::size_t base_alignment, bool owned)
      : base_(base),
        capacity_(capacity),
        base_alignment_(base_alignment),
        owned_(owned),
        tail_(capacity) {}
  void release();
  // kInvalidArgument naming `what` unless `address` is a multiple of `alignment`.
  static Status check_alignment(const void* address, std::size_t alignment, const char* what);

  std::uint8_t* base_ = nullptr;
  std::size_t capacity_ = 0;
  std::size_t base_alignment_ = kBaseAlignment;
  bool owned_ = false;
  std::size_t planned_bytes_ = 0;
  std::size_t tail_ = 0;  // the persistent region is [tail_, capacity_)
};

template <typename T>
Result<Span<T>> Arena::planned_span(std::size_t offset, std::size_t count, const char* what) const {
  if (count > SIZE_MAX / sizeof(T)) {
    return Status::error(StatusCode::kInvalidArgument, "'%s': %zu elements of %zu bytes overflow",
                         what != nullptr ? what : "(unnamed)", count, sizeof(T));
  }
  Result<void*> bytes = planned(offset, count * sizeof(T), what);
  if (!bytes.ok()) return bytes.status();
  T2MX_RETURN_IF_ERROR(check_alignment(bytes.value(), alignof(T), what));
  return Span<T>{static_cast<T*>(bytes.value()), count};
}

template <typename T>
Result<Span<T>> Arena::allocate_persistent_span(std::size_t count, const char* what) {
  if (count > SIZE_MAX / sizeof(T)) {
    return Status::error(StatusCode::kInvalidArgument, "'%s': %zu elements of %zu bytes overflow",
                         what != nullptr ? what : "(unnamed)", count, sizeof(T));
  }
  Result<void*> bytes = allocate_persistent(count * sizeof(T), alignof(T), what);
  if (!bytes.ok()) return bytes.status();
  return Span<T>{static_cast<T*>(bytes.value()), count};
}

}  // namespace arena
}  // namespace t2mx
