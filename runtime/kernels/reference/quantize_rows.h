// Reference quantization of fp32 activations. Dynamic per row (the input side of a
// kDynamicPerRow layer): scale_r = absmax_r / 127, q = round_half_even(x * (127 / absmax_r)) in
// [-127, 127]; an all-zero row gets scale 0 and q = 0. Static per tensor (a kStaticPerTensor
// layer): q = clamp(round_half_even(x / scale) + zero_point, -128, 127). Inputs must be finite.
#pragma once

#include <cstddef>
#include <cstdint>

namespace t2mx::kernels::reference {

// x [rows][cols] -> q [rows][cols], scales [rows]. No allocation.
void quantize_rows(const float* x, int rows, int cols, std::int8_t* q, float* scales);

// x [n] -> q [n] with one calibrated scale and zero point. No allocation.
void quantize_static(const float* x, std::size_t n, float scale, std::int32_t zero_point,
                     std::int8_t* q);

}  // namespace t2mx::kernels::reference
