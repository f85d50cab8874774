// Reference dynamic per-row quantization of fp32 activations (the input side of a
// kDynamicPerRow linear layer): scale_r = absmax_r / 127, q = round_half_even(x * (127 /
// absmax_r)) in [-127, 127]; an all-zero row gets scale 0 and q = 0. Inputs must be finite.
#pragma once

#include <cstdint>

namespace t2mx::kernels::reference {

// x [rows][cols] -> q [rows][cols], scales [rows]. No allocation.
void quantize_rows(const float* x, int rows, int cols, std::int8_t* q, float* scales);

}  // namespace t2mx::kernels::reference
