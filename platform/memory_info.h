// How much memory the machine can give a process now, for checks that refuse work which cannot
// fit (a training batch) before it starts rather than being killed halfway.
#pragma once

#include <cstdint>

namespace t2mx::platform {

// Bytes available without swapping: Linux's MemAvailable (/proc/meminfo: free memory plus the
// page cache and reclaimable slabs the kernel can drop), else the free physical pages; 0 when
// neither can be read (callers then skip their check).
std::uint64_t available_memory_bytes();

}  // namespace t2mx::platform
