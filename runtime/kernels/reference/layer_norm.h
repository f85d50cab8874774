// Reference layer norm over the last dimension (PyTorch nn.LayerNorm): per row,
// y = (x - mean) / sqrt(var + eps) * gamma + beta, var biased (divided by cols). fp32.
#pragma once

namespace t2mx::kernels::reference {

// x, y [rows][cols] (may alias); gamma, beta [cols]. No allocation.
void layer_norm(const float* x, int rows, int cols, const float* gamma, const float* beta,
                float eps, float* y);

}  // namespace t2mx::kernels::reference
