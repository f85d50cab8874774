// Showing untrusted bytes (a file's identifier, a parser's offending token) inside a Status
// message or on a terminal: printable ASCII stays as it is, everything else (and the
// backslash) becomes \xNN, so binary junk never reaches stderr raw. No heap.
#pragma once

#include <cstddef>
#include <cstdio>

namespace t2mx {

// Writes the escaped form of `data[0, size)` into `out` (capacity `out_size`, always
// NUL-terminated when out_size > 0), stopping early rather than splitting an escape when it
// does not fit. Returns `out`.
inline const char* escape_unprintable(const char* data, std::size_t size, char* out,
                                      std::size_t out_size) {
  if (out_size == 0) return out;
  std::size_t used = 0;
  out[0] = '\0';
  for (std::size_t i = 0; i < size; ++i) {
    const unsigned char c = static_cast<unsigned char>(data[i]);
    const bool plain = c >= 0x20 && c < 0x7f && c != '\\';
    const std::size_t need = plain ? 1 : 4;
    if (used + need + 1 > out_size) break;
    if (plain) {
      out[used++] = static_cast<char>(c);
      out[used] = '\0';
    } else {
      std::snprintf(out + used, out_size - used, "\\x%02x", c);
      used += 4;
    }
  }
  return out;
}

}  // namespace t2mx
