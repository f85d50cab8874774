// Reference upsampling (see upsample.h).
#include "runtime/kernels/reference/upsample.h"

#include <cstddef>
#include <cstring>

namespace t2mx::kernels::reference {
namespace {

void upsample_rows(const void* x, int time, std::size_t row_bytes, void* y) {
  const auto* in = static_cast<const unsigned char*>(x);
  auto* out = static_cast<unsigned char*>(y);
  for (int t = 0; t < time; ++t) {
    std::memcpy(out + (2 * static_cast<std::size_t>(t)) * row_bytes, in + t * row_bytes, row_bytes);
    std::memcpy(out + (2 * static_cast<std::size_t>(t) + 1) * row_bytes, in + t * row_bytes,
                row_bytes);
  }
}

}  // namespace

void upsample_nearest2x_f32(const float* x, int time, int channels, float* y) {
  upsample_rows(x, time, sizeof(float) * channels, y);
}

void upsample_nearest2x_int8(const std::int8_t* x, int time, int channels, std::int8_t* y) {
  upsample_rows(x, time, static_cast<std::size_t>(channels), y);
}

}  // namespace t2mx::kernels::reference
