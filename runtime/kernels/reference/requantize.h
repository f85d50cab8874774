// The rounding rules of int8 layers, written once so the reference kernels and the fast
// kernels' scalar tails agree bit for bit (see int8_layer_spec.h for the formulas).
#pragma once

#include <cmath>
#include <cstdint>

namespace t2mx::kernels::reference {

// Output multiplier of int8 output: (input_scale * w_scale) / output_scale, in this order.
inline float int8_output_multiplier(float input_scale, float weight_scale, float output_scale) {
  return (input_scale * weight_scale) / output_scale;
}

// v = acc * multiplier, clamped to the int8 range around zero_point, rounded half to even.
inline std::int8_t requantize_to_int8(std::int32_t acc, float multiplier, std::int32_t zero_point) {
  float v = static_cast<float>(acc) * multiplier;
  const float lo = static_cast<float>(-128 - zero_point);
  const float hi = static_cast<float>(127 - zero_point);
  v = v < lo ? lo : (v > hi ? hi : v);
  return static_cast<std::int8_t>(static_cast<std::int32_t>(std::nearbyint(v)) + zero_point);
}

}  // namespace t2mx::kernels::reference
