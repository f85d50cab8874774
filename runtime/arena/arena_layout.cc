// ArenaLayout: named buffers -> plan -> arenas and typed spans; see arena_layout.h.
#include "runtime/arena/arena_layout.h"

namespace t2mx {
namespace arena {

BufferId ArenaLayout::add(const char* name, std::size_t size, std::size_t alignment, int first_use,
                          int last_use) {
  Entry entry;
  entry.name = name != nullptr ? name : "";
  entry.request.size = size;
  entry.request.alignment = alignment;
  entry.request.first_use = first_use;
  entry.request.last_use = last_use;
  entries_.push_back(std::move(entry));
  planned_ = false;
  return entries_.size() - 1;
}

Status ArenaLayout::plan() {
  planned_ = false;
  std::vector<BufferRequest> requests;
  requests.reserve(entries_.size());
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    const Entry& e = entries_[i];
    if (e.size_overflowed) {
      return Status::error(StatusCode::kInvalidArgument,
                           "request %zu ('%s'): element count overflows size_t bytes", i,
                           e.name.c_str());
    }
    // Names are taken now, not at add(): growing entries_ may have moved the strings.
    BufferRequest r = e.request;
    r.name = e.name.c_str();
    requests.push_back(r);
  }
  offsets_.assign(entries_.size(), 0);
  T2MX_RETURN_IF_ERROR(plan_arena(requests.data(), requests.size(), offsets_.data(), &summary_));
  planned_ = true;
  return Status::success();
}

std::size_t ArenaLayout::required_alignment() const {
  return summary_.max_alignment > Arena::kBaseAlignment ? summary_.max_alignment
                                                        : Arena::kBaseAlignment;
}

PlannedBuffer ArenaLayout::buffer(BufferId id) const {
  PlannedBuffer b;
  if (id >= entries_.size()) return b;
  const Entry& e = entries_[id];
  b.offset = planned_ ? offsets_[id] : 0;
  b.size = e.request.size;
  b.alignment = e.request.alignment;
  b.name = e.name.c_str();
  return b;
}

Result<Arena> ArenaLayout::allocate_arena(std::size_t persistent_bytes) const {
  if (!planned_) {
    return Status::error(StatusCode::kFailedPrecondition, "allocate_arena called before plan()");
  }
  if (persistent_bytes > SIZE_MAX - required_bytes()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "persistent_bytes %zu plus the plan's %zu bytes overflow",
                         persistent_bytes, required_bytes());
  }
  Result<Arena> arena = Arena::allocate(required_bytes() + persistent_bytes, required_alignment());
  if (!arena.ok()) return arena.status();
  T2MX_RETURN_IF_ERROR(arena.value().reserve_planned(required_bytes(), "layout"));
  return arena;
}

Result<Arena> ArenaLayout::wrap_arena(void* buffer, std::size_t buffer_bytes) const {
  if (!planned_) {
    return Status::error(StatusCode::kFailedPrecondition, "wrap_arena called before plan()");
  }
  if (buffer_bytes < required_bytes()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "buffer_bytes %zu is smaller than the %zu bytes the plan needs",
                         buffer_bytes, required_bytes());
  }
  Result<Arena> arena = Arena::wrap(buffer, buffer_bytes, required_alignment());
  if (!arena.ok()) return arena.status();
  T2MX_RETURN_IF_ERROR(arena.value().reserve_planned(required_bytes(), "layout"));
  return arena;
}

Status ArenaLayout::check_id(BufferId id) const {
  if (id >= entries_.size()) {
    return Status::error(StatusCode::kInvalidArgument, "buffer id %zu is not in the layout (%zu)",
                         id, entries_.size());
  }
  if (!planned_) {
    return Status::error(StatusCode::kFailedPrecondition, "buffer '%s' read before plan()",
                         entries_[id].name.c_str());
  }
  return Status::success();
}

Result<void*> ArenaLayout::pointer(const Arena& arena, BufferId id) const {
  T2MX_RETURN_IF_ERROR(check_id(id));
  const PlannedBuffer b = buffer(id);
  return arena.planned(b.offset, b.size, b.name);
}

}  // namespace arena
}  // namespace t2mx
