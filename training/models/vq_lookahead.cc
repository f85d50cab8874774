// Decoder look-ahead from the architecture: walks T2M-GPT's decoder layers backwards from an
// output frame, adding each convolution's right reach and halving at each nearest upsampling.
#include "training/models/vq_lookahead.h"

#include <algorithm>
#include <vector>

namespace t2mx::models {
namespace {

// One decoder layer as far as timing goes: a stride-1 convolution that reaches `right` frames
// ahead at its rate, or a x2 nearest upsampling.
struct TimingLayer {
  bool upsample = false;
  int right = 0;
};

// The decoder, input to output (vq_vae.cc builds the same layers).
std::vector<TimingLayer> decoder_timing(const VqConfig& c) {
  std::vector<TimingLayer> layers;
  auto conv = [&](int total) { layers.push_back({false, conv_padding(c, total).right}); };
  conv(2);  // model.0: k3
  for (int stage = 0; stage < c.down_t; ++stage) {
    // Resnet1D: each pre-activation block adds the reach of its k3 (dilated) and k1 convs; the
    // identity path reaches 0, the branch reaches further, so the block reaches the branch's sum.
    int dilation = 1;
    for (int d = 1; d < c.depth; ++d) dilation *= c.dilation_growth;
    int reach = 0;
    for (int d = 0; d < c.depth; ++d) {
      reach += conv_padding(c, 2 * dilation).right;
      dilation /= std::max(1, c.dilation_growth);
    }
    layers.push_back({false, reach});
    layers.push_back({true, 0});
    conv(2);
  }
  conv(2);
  conv(2);
  return layers;
}

}  // namespace

ConvPad conv_padding(const VqConfig& config, int total) {
  ConvPad pad;
  pad.right = total / 2;
  if (config.padding == ConvPadding::kCausal)
    pad.right = std::min(config.causal_right_pad, pad.right);
  pad.left = total - pad.right;
  return pad;
}

int frames_per_token(const VqConfig& config) {
  return 1 << config.down_t;
}

int decoder_lookahead_tokens(const VqConfig& config) {
  const std::vector<TimingLayer> layers = decoder_timing(config);
  int lookahead = 0;
  // Output frame j of token 0 (j < U): the last input token it depends on.
  for (int frame = 0; frame < frames_per_token(config); ++frame) {
    int index = frame;
    for (auto it = layers.rbegin(); it != layers.rend(); ++it) {
      index = it->upsample ? index / 2 : index + it->right;
    }
    lookahead = std::max(lookahead, index);
  }
  return lookahead;
}

}  // namespace t2mx::models
