// VQ-VAE experts: shapes, the EMA quantizer against hand computations, dead-code reset,
// straight-through gradients, the decoder look-ahead (function vs perturbation), masking, and
// that a few optimiser steps lower the loss.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "training/models/vq_lookahead.h"
#include "training/models/vq_vae.h"

namespace t2mx::models {
namespace {

VqConfig tiny_vq(int input_dim = 3) {
  VqConfig c;
  c.input_dim = input_dim;
  c.width = 16;
  c.code_dim = 4;
  c.codebook_size = 8;
  c.down_t = 2;
  c.depth = 2;
  c.dilation_growth = 3;
  c.velocity_alpha = 0.5f;
  c.velocity_begin = 1;
  c.velocity_end = 3;
  return c;
}

// A smooth fixed batch: (B, T, D) sinusoids of different phases.
torch::Tensor smooth_motion(int64_t batch, int64_t frames, int64_t dim) {
  const torch::Tensor t = torch::arange(frames, torch::kFloat).view({1, frames, 1});
  const torch::Tensor phase = torch::arange(batch * dim, torch::kFloat).view({batch, 1, dim});
  return torch::sin(0.2 * t + phase);
}

TEST(VqVae, ShapesOfEncoderQuantizerAndDecoder) {
  torch::manual_seed(0);
  VqVae vq(tiny_vq(5));
  const torch::Tensor motion = torch::randn({2, 32, 5});
  const VqOutput out = vq(motion);
  EXPECT_EQ(out.reconstruction.sizes(), torch::IntArrayRef({2, 32, 5}));
  EXPECT_EQ(out.quantizer.codes.sizes(), torch::IntArrayRef({2, 8}));
  EXPECT_EQ(out.quantizer.quantized.sizes(), torch::IntArrayRef({2, 4, 8}));
  vq->eval();
  EXPECT_EQ(vq->encode(motion).sizes(), torch::IntArrayRef({2, 8}));
  EXPECT_EQ(vq->decode(vq->encode(motion)).sizes(), torch::IntArrayRef({2, 32, 5}));
  for (ConvPadding padding : {ConvPadding::kSymmetric, ConvPadding::kCausal}) {
    VqConfig c = tiny_vq(5);
    c.padding = padding;
    VqVae causal(c);
    EXPECT_EQ(causal(motion).reconstruction.sizes(), torch::IntArrayRef({2, 32, 5}));
  }
}

TEST(EmaQuantizer, UpdateMatchesAHandComputation) {
  EmaQuantizer q(2, 2, /*decay=*/0.5f);
  q->codebook.copy_(torch::tensor({{0.f, 0.f}, {10.f, 10.f}}));
  q->code_sum.copy_(torch::tensor({{0.f, 0.f}, {20.f, 20.f}}));
  q->code_count.copy_(torch::tensor({1.f, 2.f}));
  q->initialized.fill_(1.0);
  q->train();
  // Two latents (B=1, d=2, T=2): (1, 1) -> code 0, (9, 11) -> code 1.
  const torch::Tensor latents = torch::tensor({{{1.f, 9.f}, {1.f, 11.f}}});
  const QuantizerOutput out = q(latents);
  EXPECT_TRUE(torch::equal(out.codes, torch::tensor({{0, 1}}, torch::kLong)));
  // Codewords come from the codebook before the update (T2M-GPT's order).
  EXPECT_TRUE(torch::allclose(out.codewords, torch::tensor({{{0.f, 10.f}, {0.f, 10.f}}})));
  // code_sum = 0.5 old + 0.5 batch sum; code_count likewise; codebook = sum / count.
  EXPECT_TRUE(torch::allclose(q->code_sum, torch::tensor({{0.5f, 0.5f}, {14.5f, 15.5f}})));
  EXPECT_TRUE(torch::allclose(q->code_count, torch::tensor({1.0f, 1.5f})));
  EXPECT_TRUE(
      torch::allclose(q->codebook, torch::tensor({{0.5f, 0.5f}, {14.5f / 1.5f, 15.5f / 1.5f}})));
  EXPECT_NEAR(out.perplexity.item<float>(), 2.0f, 1e-4f);  // two codes, used equally
  EXPECT_EQ(out.active_codes.item<float>(), 2.0f);
}

TEST(EmaQuantizer, DeadCodeIsReplacedByALatentOfTheBatch) {
  torch::manual_seed(3);
  EmaQuantizer q(4, 2, /*decay=*/0.5f);
  q->codebook.copy_(torch::tensor({{0.f, 0.f}, {5.f, 0.f}, {0.f, 5.f}, {100.f, 100.f}}));
  q->code_sum.copy_(q->codebook * 2.0);
  q->code_count.fill_(2.0);
  q->code_count[3] = 1.0;  // after the update 0.5 < 1: dead
  q->initialized.fill_(1.0);
  q->train();
  // Four latents (no tiling noise, as the batch has K rows), none near code 3.
  const torch::Tensor flat =
      torch::tensor({{0.1f, 0.2f}, {5.2f, 0.1f}, {0.3f, 4.9f}, {4.8f, -0.2f}});
  const torch::Tensor latents = flat.t().unsqueeze(0);  // (1, 2, 4)
  q(latents);
  const torch::Tensor replaced = q->codebook[3];
  bool found = false;
  for (int i = 0; i < 4; ++i) found = found || torch::equal(replaced, flat[i]);
  EXPECT_TRUE(found) << replaced;
  EXPECT_LT(q->code_count[3].item<float>(), 1.0f);
  // Live codes follow their EMA means.
  EXPECT_TRUE(torch::allclose(q->codebook[0], (q->code_sum[0] / q->code_count[0])));
}

TEST(EmaQuantizer, RepeatedCodewordsTakeTheFirstCopyWhateverTheRounding) {
  EmaQuantizer q(5, 3, 0.99f);
  q->codebook.copy_(torch::tensor(
      {{1.f, 2.f, 3.f}, {4.f, 4.f, 4.f}, {1.f, 2.f, 3.f}, {1.f, 2.f, 3.f}, {9.f, 0.f, 0.f}}));
  // The same latent, perturbed in its last bits as another batch split or thread count would
  // compute it, and alone or among other rows (a matrix of another shape).
  const torch::Tensor latent = torch::tensor({{1.f, 2.f, 3.f}});
  for (float nudge : {0.f, 1e-7f, -1e-7f, 3e-7f}) {
    const torch::Tensor x = latent + nudge;
    EXPECT_EQ(q->quantize(x).item<int64_t>(), 0) << nudge;
    const torch::Tensor many = torch::cat({torch::randn({37, 3}) * 5.0, x, torch::randn({6, 3})});
    EXPECT_EQ(q->quantize(many)[37].item<int64_t>(), 0) << nudge;
  }
  // A copy that differs from the first in its last bits, and the latent is that copy exactly.
  q->codebook[3].copy_(torch::tensor({1.f, 2.f, 3.f}) + 2.5e-7f);
  EXPECT_EQ(q->quantize(q->codebook[3].unsqueeze(0)).item<int64_t>(), 0);
  // A code that is nearer by more than rounding still wins.
  EXPECT_EQ(q->quantize(torch::tensor({{3.9f, 4.f, 4.f}})).item<int64_t>(), 1);
  EXPECT_EQ(q->quantize(torch::tensor({{8.f, 0.5f, 0.f}})).item<int64_t>(), 4);
}

TEST(EmaQuantizer, FirstTrainingBatchInitialisesTheCodebookFromLatents) {
  torch::manual_seed(1);
  EmaQuantizer q(6, 3, 0.99f);
  q->train();
  const torch::Tensor latents = torch::randn({1, 3, 2});  // 2 rows < K: tiled with small noise
  q(latents);
  EXPECT_EQ(q->initialized.item<float>(), 1.0f);
  const torch::Tensor flat = latents[0].t();
  for (int k = 0; k < 6; ++k) {
    const torch::Tensor distance = (flat - q->codebook[k]).norm(2, 1).min();
    EXPECT_LT(distance.item<float>(), 0.1f);
  }
}

TEST(EmaQuantizer, StraightThroughGradientIsIdentity) {
  EmaQuantizer q(4, 2, 0.99f);
  q->codebook.copy_(torch::tensor({{0.f, 0.f}, {1.f, 0.f}, {0.f, 1.f}, {1.f, 1.f}}));
  q->initialized.fill_(1.0);
  q->eval();
  const torch::Tensor latents = torch::randn({2, 2, 3}, torch::requires_grad());
  const QuantizerOutput out = q(latents);
  const torch::Tensor weights = torch::randn({2, 2, 3});
  (out.quantized * weights).sum().backward();
  EXPECT_TRUE(torch::allclose(latents.grad(), weights));
  // The forward value is the codeword.
  EXPECT_TRUE(torch::allclose(out.quantized, out.codewords));
}

// Which token ahead of a frame's own token first changes it: perturb latent token p, find the
// earliest changed frame j, look-ahead = p - j / U.
int measured_lookahead(const VqConfig& config) {
  torch::manual_seed(11);
  VqVae vq(config);
  vq->eval();
  torch::NoGradGuard no_grad;
  const int tokens = 64, p = 40;
  const torch::Tensor latents = torch::randn({1, config.code_dim, tokens});
  torch::Tensor perturbed = latents.clone();
  perturbed.select(2, p).add_(3.0);
  const torch::Tensor changed =
      (vq->decode_latents(latents) - vq->decode_latents(perturbed)).abs().amax(2)[0] > 0;
  const torch::Tensor frames = changed.nonzero();
  if (frames.numel() == 0) return -1;
  const int first = frames.min().item<int>();
  return p - first / frames_per_token(config);
}

TEST(VqLookahead, FunctionAgreesWithPerturbationForSymmetricAndCausalPadding) {
  VqConfig symmetric = tiny_vq();
  VqConfig causal = tiny_vq();
  causal.padding = ConvPadding::kCausal;
  VqConfig bounded = tiny_vq();
  bounded.padding = ConvPadding::kCausal;
  bounded.causal_right_pad = 1;
  VqConfig deep = tiny_vq();
  deep.depth = 3;
  deep.down_t = 1;
  for (const VqConfig& c : {symmetric, causal, bounded, deep}) {
    EXPECT_EQ(decoder_lookahead_tokens(c), measured_lookahead(c))
        << "padding " << static_cast<int>(c.padding) << " right " << c.causal_right_pad << " depth "
        << c.depth << " down_t " << c.down_t;
  }
  EXPECT_EQ(decoder_lookahead_tokens(causal), 0);
  EXPECT_GT(decoder_lookahead_tokens(symmetric), decoder_lookahead_tokens(bounded));
  EXPECT_GT(decoder_lookahead_tokens(bounded), 0);
}

TEST(VqLookahead, T2mGptDecoderLooksTwentyTwoTokensAhead) {
  VqConfig t2m_gpt;  // width 512, depth 3, growth 3, down_t 2, symmetric
  EXPECT_EQ(decoder_lookahead_tokens(t2m_gpt), 22);
  t2m_gpt.padding = ConvPadding::kCausal;
  EXPECT_EQ(decoder_lookahead_tokens(t2m_gpt), 0);
}

TEST(VqLoss, MaskedOutSampleGetsZeroGradientAndDoesNotMoveTheCodebook) {
  torch::manual_seed(2);
  VqVae vq(tiny_vq());
  vq->train();
  vq(smooth_motion(2, 16, 3));  // initialises the codebook
  const torch::Tensor codebook = vq->quantizer->codebook.clone();
  const torch::Tensor motion = smooth_motion(2, 16, 3).requires_grad_(true);
  const torch::Tensor mask = torch::tensor({true, false});
  const VqOutput out = vq(motion, mask);
  vq_loss(vq->config(), motion, out, mask).total.backward();
  EXPECT_EQ(motion.grad()[1].abs().max().item<float>(), 0.0f);
  EXPECT_GT(motion.grad()[0].abs().max().item<float>(), 0.0f);

  const torch::Tensor none = torch::tensor({false, false});
  const torch::Tensor before = vq->quantizer->codebook.clone();
  vq(motion.detach(), none);
  EXPECT_TRUE(torch::equal(vq->quantizer->codebook, before));
  EXPECT_FALSE(torch::equal(codebook, torch::zeros_like(codebook)));
}

TEST(VqLoss, LossIsTheWeightedSumOfItsTerms) {
  torch::manual_seed(4);
  const VqConfig config = tiny_vq();
  VqVae vq(config);
  const torch::Tensor motion = smooth_motion(2, 16, 3);
  const VqOutput out = vq(motion);
  const VqLoss loss = vq_loss(config, motion, out);
  const float expected = loss.reconstruction.item<float>() +
                         config.commit_beta * loss.commitment.item<float>() +
                         config.velocity_alpha * loss.velocity.item<float>();
  EXPECT_NEAR(loss.total.item<float>(), expected, 1e-6f);
  const torch::Tensor recon = torch::smooth_l1_loss(out.reconstruction, motion);
  EXPECT_NEAR(loss.reconstruction.item<float>(), recon.item<float>(), 1e-6f);
  EXPECT_GT(loss.velocity.item<float>(), 0.0f);
}

TEST(VqLoss, AFewOptimiserStepsLowerTheReconstructionLoss) {
  torch::manual_seed(5);
  const VqConfig config = tiny_vq();
  VqVae vq(config);
  vq->train();
  torch::optim::AdamW optimizer(vq->parameters(), torch::optim::AdamWOptions(5e-3));
  const torch::Tensor motion = smooth_motion(2, 16, 3);
  float first = 0.0f, last = 0.0f;
  for (int step = 0; step < 25; ++step) {
    const VqLoss loss = vq_loss(config, motion, vq(motion));
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
    if (step == 0) first = loss.reconstruction.item<float>();
    last = loss.reconstruction.item<float>();
  }
  EXPECT_LT(last, 0.7f * first) << first << " -> " << last;
}

}  // namespace
}  // namespace t2mx::models
