// Reference softmax over the last dimension, fp32: y_i = exp(x_i - max) / sum_j exp(x_j - max).
#pragma once

namespace t2mx::kernels::reference {

// x, y [rows][cols] (may alias). No allocation.
void softmax(const float* x, int rows, int cols, float* y);

}  // namespace t2mx::kernels::reference
