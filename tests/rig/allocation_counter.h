// Counts the heap allocations of a test program: allocation_counter.cc replaces the global
// operator new (in its own translation unit, so no caller sees the malloc/free pairing).
#pragma once

namespace t2mx::rig::testing {

// Number of operator new calls so far in this process.
long heap_allocations();

}  // namespace t2mx::rig::testing
