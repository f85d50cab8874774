// Reference element-wise activations: ReLU (fp32 and int8) and GELU (fp32).
#pragma once

#include <cstdint>

namespace t2mx::kernels {

// kErf is PyTorch's nn.GELU() default, 0.5 x (1 + erf(x / sqrt 2)), which T2M-GPT uses;
// kTanh is the approximation 0.5 x (1 + tanh(sqrt(2/pi) (x + 0.044715 x^3))).
enum class GeluApproximation { kErf, kTanh };

}  // namespace t2mx::kernels

namespace t2mx::kernels::reference {

// y = max(x, 0); x and y [count] may alias.
void relu_f32(const float* x, int count, float* y);
// int8 with zero point zp: real 0 is zp, so y = max(x, zp).
void relu_int8(const std::int8_t* x, int count, std::int32_t zero_point, std::int8_t* y);
// kErf is gelu_erf below (the rational erf of float_kernels_impl.h, within a few ulp of
// libm's); kTanh uses libm's tanhf (no model of t2mx uses it).
void gelu(const float* x, int count, GeluApproximation approximation, float* y);
// The exact-erf GELU and CLIP's QuickGELU x / (1 + exp(-1.702 x)), as float_kernels_impl.h
// defines them (defined in float_kernels_reference.cc). In place allowed.
void gelu_erf(const float* x, int count, float* y);
void quick_gelu(const float* x, int count, float* y);

}  // namespace t2mx::kernels::reference
