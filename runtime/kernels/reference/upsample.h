// Reference nearest-neighbour upsampling by 2 over time (nn.Upsample(scale_factor=2,
// mode="nearest") of T2M-GPT's decoder), activations [time][channels]:
// y[2t] = y[2t+1] = x[t].
#pragma once

#include <cstdint>

namespace t2mx::kernels::reference {

// x [time][channels] -> y [2 * time][channels]; x and y must not overlap.
void upsample_nearest2x_f32(const float* x, int time, int channels, float* y);
void upsample_nearest2x_int8(const std::int8_t* x, int time, int channels, std::int8_t* y);

}  // namespace t2mx::kernels::reference
