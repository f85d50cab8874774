// Span: a pointer and an element count, for typed views into arena memory (C++17 has no
// std::span). Borrows: the memory belongs to whoever made the span (usually an Arena).
#pragma once

#include <cstddef>

namespace t2mx {
namespace arena {

template <typename T>
struct Span {
  T* data = nullptr;
  std::size_t size = 0;

  T& operator[](std::size_t i) const { return data[i]; }
  T* begin() const { return data; }
  T* end() const { return data + size; }
  bool empty() const { return size == 0; }
  std::size_t size_bytes() const { return size * sizeof(T); }
};

}  // namespace arena
}  // namespace t2mx
