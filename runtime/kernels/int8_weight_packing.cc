// Packing of int8 GEMM weights (see int8_weight_packing.h).
#include "runtime/kernels/int8_weight_packing.h"

#include <cstring>

namespace t2mx::kernels {

void pack_int8_weights(const std::int8_t* weights, const PackedWeightShape& shape,
                       std::int8_t* packed) {
  std::memset(packed, 0, shape.bytes());
  for (int o = 0; o < shape.out_channels; ++o) {
    for (int j = 0; j < shape.taps; ++j) {
      const std::int8_t* row =
          weights + (static_cast<std::size_t>(o) * shape.taps + j) * shape.in_channels;
      for (int i = 0; i < shape.in_channels; ++i) packed[shape.offset(o, j, i)] = row[i];
    }
  }
}

void unpack_int8_weights(const std::int8_t* packed, const PackedWeightShape& shape,
                         std::int8_t* weights) {
  for (int o = 0; o < shape.out_channels; ++o) {
    for (int j = 0; j < shape.taps; ++j) {
      std::int8_t* row =
          weights + (static_cast<std::size_t>(o) * shape.taps + j) * shape.in_channels;
      for (int i = 0; i < shape.in_channels; ++i) row[i] = packed[shape.offset(o, j, i)];
    }
  }
}

std::int32_t packed_int8_channel_sum(const std::int8_t* packed, const PackedWeightShape& shape,
                                     int o) {
  std::int32_t sum = 0;
  for (int j = 0; j < shape.taps; ++j) {
    for (int i = 0; i < shape.in_channels; ++i) sum += packed[shape.offset(o, j, i)];
  }
  return sum;
}

}  // namespace t2mx::kernels
