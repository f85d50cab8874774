// XNNPACK's routing allocator (see xnnpack_memory.h).
#include "runtime/kernels/xnnpack/xnnpack_memory.h"

#include <xnnpack.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace t2mx::kernels::xnnpack {
namespace {

// Written just before every block this allocator hands out, so a free knows where the block
// came from whichever scope (or none) is open when XNNPACK frees it.
struct BlockHeader {
  std::uint64_t magic;
  std::uint64_t size;
  void* heap_base;  // what to free(); null for region blocks
  std::uint64_t unused;
};
constexpr std::uint64_t kMagic = 0x7432'6d78'786e'6e70ULL;  // "t2mxxnnp"
constexpr std::size_t kMinAlignment = 16;
constexpr std::size_t kRegionAlignment = 64;  // what the region's base guarantees

thread_local XnnpackArenaScope* current_scope = nullptr;

std::size_t round_up(std::size_t n, std::size_t alignment) {
  return (n + alignment - 1) / alignment * alignment;
}

BlockHeader* header_of(void* block) {
  return reinterpret_cast<BlockHeader*>(static_cast<unsigned char*>(block) - sizeof(BlockHeader));
}

}  // namespace

struct RoutingAllocator {
  static void* aligned_allocate(void*, size_t alignment, size_t size) {
    if (alignment < kMinAlignment) alignment = kMinAlignment;
    if ((alignment & (alignment - 1)) != 0) return nullptr;
    XnnpackArenaScope* scope = current_scope;
    // Where the block would start in a region, measured or real.
    std::size_t offset = 0, end = 0;
    if (scope != nullptr) {
      offset = round_up(scope->used_ + sizeof(BlockHeader), alignment);
      end = offset + size;
    }
    void* block = nullptr;
    void* heap_base = nullptr;
    if (scope != nullptr && scope->region_ != nullptr) {
      if (alignment > kRegionAlignment || end > scope->capacity_) {
        scope->exhausted_ = true;
        return nullptr;
      }
      block = scope->region_ + offset;
    } else {
      heap_base = std::malloc(size + sizeof(BlockHeader) + alignment);
      if (heap_base == nullptr) return nullptr;
      const auto at = reinterpret_cast<std::uintptr_t>(heap_base) + sizeof(BlockHeader);
      block = reinterpret_cast<void*>(round_up(at, alignment));
    }
    if (scope != nullptr) scope->used_ = end;
    *header_of(block) = BlockHeader{kMagic, size, heap_base, 0};
    return block;
  }
  static void* allocate(void* context, size_t size) {
    return aligned_allocate(context, kMinAlignment, size);
  }
  static void deallocate(void*, void* block) {
    if (block == nullptr) return;
    const BlockHeader* h = header_of(block);
    if (h->magic != kMagic) std::abort();  // not ours: XNNPACK's memory is not routed here
    if (h->heap_base != nullptr) std::free(h->heap_base);
  }
  // A new block (from the open scope, or the heap) with the old contents; the old one is
  // released only when that succeeded, as XNNPACK expects.
  static void* reallocate(void* context, void* block, size_t size) {
    if (block == nullptr) return allocate(context, size);
    void* moved = allocate(context, size);
    if (moved == nullptr) return nullptr;
    const std::size_t old = header_of(block)->size;
    std::memcpy(moved, block, old < size ? old : size);
    deallocate(context, block);
    return moved;
  }
};

XnnpackArenaScope::XnnpackArenaScope(void* region, std::size_t bytes)
    : region_(static_cast<unsigned char*>(region)),
      capacity_(region == nullptr ? 0 : bytes),
      outer_(current_scope) {
  current_scope = this;
}

XnnpackArenaScope::~XnnpackArenaScope() {
  current_scope = outer_;
}

namespace {

Status initialize_once(bool* routed) {
  static const xnn_allocator allocator = {
      /*context=*/nullptr,
      &RoutingAllocator::allocate,
      &RoutingAllocator::reallocate,
      &RoutingAllocator::deallocate,
      &RoutingAllocator::aligned_allocate,
      &RoutingAllocator::deallocate,
  };
  const xnn_status status = xnn_initialize(&allocator);
  if (status != xnn_status_success) {
    return Status::error(StatusCode::kFailedPrecondition, "xnn_initialize failed (status %d)",
                         static_cast<int>(status));
  }
  // XNNPACK keeps the first allocator it was given: check that it is ours with a probe
  // operator, whose memory a measuring scope must see.
  const float weight = 1.0f, bias = 0.0f;
  xnn_operator_t probe = nullptr;
  std::size_t seen = 0;
  {
    XnnpackArenaScope measure(nullptr, 0);
    if (xnn_create_convolution2d_nhwc_f32(0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, &weight,
                                          &bias, -1e30f, 1e30f, 0, &probe) != xnn_status_success) {
      return Status::error(StatusCode::kInternal, "xnnpack: the allocator probe failed");
    }
    seen = measure.plan_bytes();
  }
  xnn_delete_operator(probe);
  *routed = seen > 0;
  return Status::success();
}

struct InitState {
  Status status;
  bool routed = false;
};

const InitState& init_state() {
  static std::once_flag once;
  static InitState state;
  std::call_once(once, [] { state.status = initialize_once(&state.routed); });
  return state;
}

}  // namespace

Status initialize_xnnpack() {
  return init_state().status;
}

Status require_routed_xnnpack_memory() {
  const InitState& s = init_state();
  T2MX_RETURN_IF_ERROR(s.status);
  if (!s.routed) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "xnnpack: another library initialised XNNPACK with its own allocator, so "
                         "its operators cannot live in a session's arena");
  }
  return Status::success();
}

}  // namespace t2mx::kernels::xnnpack
