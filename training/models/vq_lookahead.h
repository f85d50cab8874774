// How far ahead a VQ-VAE decoder looks: the padding rule shared by the module builder
// (vq_vae.cc) and the look-ahead count computed from the architecture, so streaming latency can
// be read off a config before anything is trained. Torch-free.
//
// Look-ahead L (tokens): the largest d such that changing token t + d changes some output frame
// of token t (frames t*U .. t*U + U - 1, U = 2^down_t). A streaming decoder must wait for L
// tokens past the frames it wants to emit. T2M-GPT's symmetric decoder (depth 3, growth 3,
// down_t 2) gives L = 22 tokens (88 frames, 2.9 s at 30 fps); strictly causal padding gives 0.
#pragma once

#include "training/models/model_config.h"

namespace t2mx::models {

struct ConvPad {
  int left = 0;
  int right = 0;
};

// Padding of one convolution whose "same-length" total padding is `total` frames
// ((kernel - 1) * dilation for stride 1; 2 for the k=4, s=2 downsampling convolution):
// symmetric splits it (right = total / 2); causal keeps right = min(causal_right_pad, total / 2).
ConvPad conv_padding(const VqConfig& config, int total);

// Temporal upsampling of the decoder: frames per token (2^down_t).
int frames_per_token(const VqConfig& config);

// The decoder's look-ahead in tokens, computed layer by layer from the architecture.
int decoder_lookahead_tokens(const VqConfig& config);

}  // namespace t2mx::models
