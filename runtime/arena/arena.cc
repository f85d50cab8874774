// Arena: one block, a planned head and a persistent tail; see arena.h.
#include "runtime/arena/arena.h"

#include <new>

#include "runtime/arena/arena_checks.h"

namespace t2mx {
namespace arena {
namespace {

using detail::is_power_of_two;
using detail::name_or_unnamed;

Status check_base_alignment(std::size_t base_alignment) {
  if (!is_power_of_two(base_alignment) || base_alignment < Arena::kBaseAlignment) {
    return Status::error(StatusCode::kInvalidArgument,
                         "base_alignment %zu is not a power of two >= %zu", base_alignment,
                         Arena::kBaseAlignment);
  }
  return Status::success();
}

}  // namespace

Result<Arena> Arena::allocate(std::size_t capacity, std::size_t base_alignment) {
  T2MX_RETURN_IF_ERROR(check_base_alignment(base_alignment));
  if (capacity == 0) return Arena(nullptr, 0, base_alignment, false);
  void* block = ::operator new(capacity, std::align_val_t(base_alignment), std::nothrow);
  if (block == nullptr) {
    return Status::error(StatusCode::kOutOfMemory, "cannot allocate an arena of %zu bytes",
                         capacity);
  }
  return Arena(static_cast<std::uint8_t*>(block), capacity, base_alignment, true);
}

Result<Arena> Arena::wrap(void* buffer, std::size_t capacity, std::size_t base_alignment) {
  T2MX_RETURN_IF_ERROR(check_base_alignment(base_alignment));
  if (buffer == nullptr && capacity > 0) {
    return Status::error(StatusCode::kInvalidArgument, "buffer is null but capacity is %zu",
                         capacity);
  }
  if (reinterpret_cast<std::uintptr_t>(buffer) % base_alignment != 0) {
    return Status::error(StatusCode::kInvalidArgument, "buffer %p is not aligned to %zu bytes",
                         buffer, base_alignment);
  }
  return Arena(static_cast<std::uint8_t*>(buffer), capacity, base_alignment, false);
}

Arena::Arena(Arena&& other) noexcept
    : base_(other.base_),
      capacity_(other.capacity_),
      base_alignment_(other.base_alignment_),
      owned_(other.owned_),
      planned_bytes_(other.planned_bytes_),
      tail_(other.tail_) {
  other.base_ = nullptr;
  other.capacity_ = other.planned_bytes_ = other.tail_ = 0;
  other.owned_ = false;
}

Arena& Arena::operator=(Arena&& other) noexcept {
  if (this != &other) {
    release();
    base_ = other.base_;
    capacity_ = other.capacity_;
    base_alignment_ = other.base_alignment_;
    owned_ = other.owned_;
    planned_bytes_ = other.planned_bytes_;
    tail_ = other.tail_;
    other.base_ = nullptr;
    other.capacity_ = other.planned_bytes_ = other.tail_ = 0;
    other.owned_ = false;
  }
  return *this;
}

Arena::~Arena() {
  release();
}

void Arena::release() {
  if (owned_) ::operator delete(base_, std::align_val_t(base_alignment_));
  base_ = nullptr;
  owned_ = false;
}

Status Arena::reserve_planned(std::size_t bytes, const char* what) {
  if (bytes > tail_) {
    return Status::error(StatusCode::kArenaExhausted,
                         "arena exhausted: planned region '%s' asked for %zu bytes, %zu of %zu "
                         "bytes left after %zu persistent",
                         name_or_unnamed(what), bytes, tail_, capacity_, persistent_bytes());
  }
  planned_bytes_ = bytes;
  return Status::success();
}

Result<void*> Arena::planned(std::size_t offset, std::size_t size, const char* what) const {
  if (offset > planned_bytes_ || size > planned_bytes_ - offset) {
    return Status::error(StatusCode::kOutOfRange,
                         "planned buffer '%s' at offset %zu, %zu bytes, lies outside the planned "
                         "region of %zu bytes",
                         name_or_unnamed(what), offset, size, planned_bytes_);
  }
  return static_cast<void*>(base_ + offset);
}

Result<void*> Arena::allocate_persistent(std::size_t size, std::size_t alignment,
                                         const char* what) {
  if (!is_power_of_two(alignment)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "persistent buffer '%s': alignment %zu is not a power of two",
                         name_or_unnamed(what), alignment);
  }
  // Bump down from the tail, then round the address down to the alignment.
  const std::size_t left = free_bytes();
  const std::uintptr_t base = reinterpret_cast<std::uintptr_t>(base_);
  bool fits = size <= left;
  std::size_t start = 0;
  if (fits) {
    const std::uintptr_t address = (base + tail_ - size) & ~(std::uintptr_t(alignment) - 1);
    fits = address >= base + planned_bytes_ && address <= base + tail_;
    start = static_cast<std::size_t>(address - base);
  }
  if (!fits) {
    return Status::error(StatusCode::kArenaExhausted,
                         "arena exhausted: persistent buffer '%s' asked for %zu bytes aligned to "
                         "%zu, %zu of %zu bytes left",
                         name_or_unnamed(what), size, alignment, left, capacity_);
  }
  tail_ = start;
  return static_cast<void*>(base_ + start);
}

Status Arena::check_alignment(const void* address, std::size_t alignment, const char* what) {
  if (reinterpret_cast<std::uintptr_t>(address) % alignment != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "buffer '%s' at %p is not aligned to %zu bytes for its element type",
                         name_or_unnamed(what), address, alignment);
  }
  return Status::success();
}

}  // namespace arena
}  // namespace t2mx
