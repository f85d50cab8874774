// Greedy-by-size arena planning (after TFLite Micro's GreedyMemoryPlanner): the largest buffers
// are placed first, each at the lowest aligned offset that clears every already placed buffer
// whose lifetime intersects its own.
#include "runtime/arena/memory_planner.h"

#include <algorithm>
#include <cstdint>
#include <new>

#include "runtime/arena/arena_checks.h"

namespace t2mx {
namespace arena {
namespace {

using detail::is_power_of_two;
using detail::name_or_unnamed;

bool lifetimes_intersect(const BufferRequest& a, const BufferRequest& b) {
  return a.first_use <= b.last_use && b.first_use <= a.last_use;
}

// Rounds `value` up to a multiple of `alignment` (a power of two); false on overflow.
bool align_up(std::size_t value, std::size_t alignment, std::size_t* out) {
  if (value > SIZE_MAX - (alignment - 1)) return false;
  *out = (value + alignment - 1) & ~(alignment - 1);
  return true;
}

Status validate(const BufferRequest* requests, std::size_t count) {
  for (std::size_t i = 0; i < count; ++i) {
    const BufferRequest& r = requests[i];
    if (!is_power_of_two(r.alignment) || r.alignment > kMaxRequestAlignment) {
      return Status::error(StatusCode::kInvalidArgument,
                           "request %zu ('%s'): alignment %zu is not a power of two in [1, %zu]", i,
                           name_or_unnamed(r.name), r.alignment, kMaxRequestAlignment);
    }
    if (r.first_use > r.last_use) {
      return Status::error(StatusCode::kInvalidArgument,
                           "request %zu ('%s'): first_use %d is after last_use %d", i,
                           name_or_unnamed(r.name), r.first_use, r.last_use);
    }
    // Even at offset 0 the buffer must end inside size_t (so must its alignment padding).
    std::size_t padded = 0;
    if (!align_up(r.size, r.alignment, &padded)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "request %zu ('%s'): size %zu overflows the address space", i,
                           name_or_unnamed(r.name), r.size);
    }
  }
  return Status::success();
}

// The lowest offset, a multiple of `alignment`, at which `size` bytes clear every buffer in
// `neighbours` (indices of placed buffers whose lifetimes intersect, sorted by offset).
bool lowest_free_offset(const BufferRequest* requests, const std::size_t* offsets,
                        const std::size_t* neighbours, std::size_t neighbour_count,
                        std::size_t size, std::size_t alignment, std::size_t* out) {
  std::size_t candidate = 0;
  for (std::size_t k = 0; k < neighbour_count; ++k) {
    const std::size_t j = neighbours[k];
    const std::size_t begin = offsets[j];
    const std::size_t end = begin + requests[j].size;
    if (requests[j].size == 0 || end <= candidate) continue;  // wholly below the candidate
    if (size == 0 || (candidate <= begin && begin - candidate >= size)) break;  // the gap fits
    if (!align_up(end, alignment, &candidate)) return false;
  }
  if (candidate > SIZE_MAX - size) return false;
  *out = candidate;
  return true;
}

}  // namespace

std::size_t plan_arena_scratch_bytes(std::size_t count) {
  return 2 * count * sizeof(std::size_t);
}

Status plan_arena_with_scratch(const BufferRequest* requests, std::size_t count,
                               std::size_t* offsets_out, ArenaPlanSummary* summary, void* scratch,
                               std::size_t scratch_bytes) {
  if (count > 0 && requests == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "requests is null but count is %zu", count);
  }
  if (count > 0 && offsets_out == nullptr) {
    return Status::error(StatusCode::kInvalidArgument, "offsets_out is null but count is %zu",
                         count);
  }
  if (count > SIZE_MAX / (2 * sizeof(std::size_t))) {
    return Status::error(StatusCode::kInvalidArgument, "count %zu is too large to plan", count);
  }
  const std::size_t needed = plan_arena_scratch_bytes(count);
  if (count > 0 && (scratch == nullptr || scratch_bytes < needed ||
                    reinterpret_cast<std::uintptr_t>(scratch) % alignof(std::size_t) != 0)) {
    return Status::error(StatusCode::kInvalidArgument,
                         "scratch must be %zu bytes aligned to %zu, got %zu bytes at %p", needed,
                         alignof(std::size_t), scratch_bytes, scratch);
  }
  T2MX_RETURN_IF_ERROR(validate(requests, count));

  std::size_t* order = static_cast<std::size_t*>(scratch);
  std::size_t* neighbours = order + count;
  for (std::size_t i = 0; i < count; ++i) order[i] = i;
  // Largest first; ties by request index, so the plan does not depend on the sort's whims.
  std::sort(order, order + count, [requests](std::size_t a, std::size_t b) {
    if (requests[a].size != requests[b].size) return requests[a].size > requests[b].size;
    return a < b;
  });

  std::size_t total = 0;
  std::size_t max_alignment = 1;
  for (std::size_t rank = 0; rank < count; ++rank) {
    const std::size_t i = order[rank];
    const BufferRequest& r = requests[i];
    std::size_t neighbour_count = 0;
    for (std::size_t placed = 0; placed < rank; ++placed) {
      const std::size_t j = order[placed];
      if (lifetimes_intersect(r, requests[j])) neighbours[neighbour_count++] = j;
    }
    std::sort(neighbours, neighbours + neighbour_count,
              [offsets_out](std::size_t a, std::size_t b) {
                return offsets_out[a] != offsets_out[b] ? offsets_out[a] < offsets_out[b] : a < b;
              });
    std::size_t offset = 0;
    if (!lowest_free_offset(requests, offsets_out, neighbours, neighbour_count, r.size, r.alignment,
                            &offset)) {
      return Status::error(StatusCode::kInvalidArgument,
                           "request %zu ('%s'): size %zu does not fit below the end of the "
                           "address space",
                           i, name_or_unnamed(r.name), r.size);
    }
    offsets_out[i] = offset;
    total = std::max(total, offset + r.size);
    max_alignment = std::max(max_alignment, r.alignment);
  }

  if (summary != nullptr) {
    // The most bytes live at once; the maximum is reached at some buffer's first use.
    std::size_t lower_bound = 0;
    for (std::size_t i = 0; i < count; ++i) {
      std::size_t live = 0;
      for (std::size_t j = 0; j < count; ++j) {
        const int t = requests[i].first_use;
        if (requests[j].first_use <= t && t <= requests[j].last_use) live += requests[j].size;
      }
      lower_bound = std::max(lower_bound, live);
    }
    summary->buffer_count = count;
    summary->total_bytes = total;
    summary->lower_bound_bytes = lower_bound;
    summary->efficiency =
        total == 0 ? 1.0 : static_cast<double>(lower_bound) / static_cast<double>(total);
    summary->max_alignment = max_alignment;
  }
  return Status::success();
}

Status plan_arena(const BufferRequest* requests, std::size_t count, std::size_t* offsets_out,
                  ArenaPlanSummary* summary) {
  const std::size_t words = 2 * count;
  std::size_t* scratch = nullptr;
  if (count > 0) {
    if (count > SIZE_MAX / (2 * sizeof(std::size_t))) {
      return Status::error(StatusCode::kInvalidArgument, "count %zu is too large to plan", count);
    }
    scratch = new (std::nothrow) std::size_t[words];
    if (scratch == nullptr) {
      return Status::error(StatusCode::kOutOfMemory, "no memory for planning %zu buffers", count);
    }
  }
  Status status = plan_arena_with_scratch(requests, count, offsets_out, summary, scratch,
                                          words * sizeof(std::size_t));
  delete[] scratch;
  return status;
}

}  // namespace arena
}  // namespace t2mx
