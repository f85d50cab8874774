// Small checks shared by the arena and the memory planner (private to runtime/arena).
#pragma once

#include <cstddef>

namespace t2mx::arena::detail {

inline bool is_power_of_two(std::size_t x) {
  return x != 0 && (x & (x - 1)) == 0;
}

// A buffer's name for messages; null names read "(unnamed)".
inline const char* name_or_unnamed(const char* name) {
  return name != nullptr ? name : "(unnamed)";
}

}  // namespace t2mx::arena::detail
