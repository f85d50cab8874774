// Parameter counts and the step-memory estimate of each training stage (see memory_estimate.h).
#include "training/models/memory_estimate.h"

#include <algorithm>

namespace t2mx::models {
namespace {

using u64 = std::uint64_t;

constexpr u64 kFloatBytes = 4;
// Weight, gradient and AdamW's exp_avg and exp_avg_sq.
constexpr u64 kCopiesPerTrainable = 4;

u64 conv_parameters(u64 in, u64 out, u64 kernel) {
  return in * out * kernel + out;
}

u64 linear_parameters(u64 in, u64 out, bool bias = true) {
  return in * out + (bias ? out : 0);
}

u64 gpt_block_parameters(const GptConfig& c) {
  const u64 e = static_cast<u64>(c.embed_dim);
  const u64 f = static_cast<u64>(c.ff_multiplier) * e;
  return 2 * 2 * e                      // ln1, ln2
         + 4 * linear_parameters(e, e)  // key, query, value, proj
         + linear_parameters(e, f) + linear_parameters(f, e);
}

u64 branch_count(const GptConfig& c) {
  return 1 + (c.hand_branch ? 1 : 0) + (c.face_branch ? 1 : 0);
}

// Floats one transformer block keeps for backward per sample of `length` positions: the
// normalised inputs, q/k/v, the attention output and projection, the residual dropouts, the MLP's
// hidden layer before and after GELU, and the attention scores, their softmax and its dropout.
u64 transformer_block_floats(u64 length, u64 width, u64 hidden, u64 heads) {
  return 10 * length * width + 2 * length * hidden + 3 * heads * length * length;
}

// Activation floats of one VQ-VAE forward/backward on a (window, input_dim) crop.
u64 vq_activation_floats(const VqConfig& c, u64 window) {
  const u64 w = static_cast<u64>(c.width), d = static_cast<u64>(c.input_dim);
  const u64 depth = static_cast<u64>(c.depth);
  u64 floats = 2 * d * window + 2 * w * window;  // input, first conv + ReLU
  u64 length = window;
  for (int s = 0; s < c.down_t; ++s) {
    length = std::max<u64>(1, length / 2);
    floats += w * length * (1 + 5 * depth);  // strided conv, residual blocks (2 ReLU, 2 conv, +)
  }
  const u64 code = static_cast<u64>(c.code_dim), k = static_cast<u64>(c.codebook_size);
  floats += 4 * code * length + k * length;  // latents, quantised, straight-through; distances
  floats += 2 * w * length;                  // decoder input conv + ReLU
  for (int s = 0; s < c.down_t; ++s) {
    floats += 5 * depth * w * length;  // residual blocks at this rate
    length *= 2;
    floats += 2 * w * length;  // upsample, conv
  }
  floats += 2 * w * window + 4 * d * window;  // conv + ReLU, output conv, the loss terms
  return floats;
}

u64 text_activation_floats(const TextEncoderConfig& c) {
  const u64 length = static_cast<u64>(c.context_length), w = static_cast<u64>(c.width);
  return 2 * length * w +
         static_cast<u64>(c.layers) *
             transformer_block_floats(length, w, 4 * w, static_cast<u64>(c.heads)) +
         length * w;
}

u64 gpt_activation_floats_per_sample(const ModelConfig& config) {
  const GptConfig& g = config.gpt;
  const u64 length = static_cast<u64>(g.block_size), e = static_cast<u64>(g.embed_dim);
  const u64 classes = static_cast<u64>(g.codebook_size) + 1;
  const u64 layers =
      static_cast<u64>(g.base_layers) + static_cast<u64>(g.branch_layers) * branch_count(g);
  u64 floats = 3 * length * e;  // token and condition embeddings, positions, dropout
  floats += layers * transformer_block_floats(length, e, static_cast<u64>(g.ff_multiplier) * e,
                                              static_cast<u64>(g.heads));
  floats += branch_count(g) * (length * e + 2 * length * classes);  // ln_f, logits, log-softmax
  const ConsistencyConfig& k = config.consistency;
  if (consistency_applies(config)) {
    const u64 h = static_cast<u64>(k.hidden_dim), directions = k.bidirectional ? 2 : 1;
    // Per extractor: softmax, one-hot, their concatenation and mask; the input projection; the
    // GRU's gates and states per step; the output and its normalisation.
    floats += branch_count(g) * (4 * length * classes + length * h + directions * 12 * length * h +
                                 3 * length * static_cast<u64>(k.feature_dim));
  }
  if (config.text.trainable) floats += text_activation_floats(config.text);
  return floats;
}

// Contrastive score matrices (B x B per position) of the consistency pairs: per batch. In
// double: B^2 of an absurd batch would overflow 64 bits.
double consistency_batch_floats(const ModelConfig& config, double batch) {
  const GptConfig& g = config.gpt;
  if (!consistency_applies(config)) return 0.0;
  const double pairs = branch_count(g) == 3 ? 3.0 : 1.0;
  return pairs * 2.0 * 4.0 * static_cast<double>(g.block_size) * batch * batch;
}

u64 saturated_bytes(double floats) {
  const double bytes = floats * static_cast<double>(kFloatBytes);
  return bytes >= 1.8e19 ? ~u64{0} : static_cast<u64>(bytes);
}

u64 largest_vq_parameters(const ModelConfig& config) {
  return std::max({vq_parameter_count(config.body), vq_parameter_count(config.hand),
                   vq_parameter_count(config.face)});
}

const VqConfig& largest_vq(const ModelConfig& config) {
  const VqConfig* largest = &config.body;
  for (const VqConfig* v : {&config.hand, &config.face}) {
    if (vq_activation_floats(*v, 64) > vq_activation_floats(*largest, 64)) largest = v;
  }
  return *largest;
}

u64 codebook_floats(const VqConfig& c) {
  // codebook, EMA code_sum, code_count
  return 2 * static_cast<u64>(c.codebook_size) * static_cast<u64>(c.code_dim) +
         static_cast<u64>(c.codebook_size);
}

u64 activation_floats_per_sample(const ModelConfig& config, TrainingStageKind stage) {
  const u64 window = static_cast<u64>(std::max(config.optim.window_frames, 1));
  switch (stage) {
    case TrainingStageKind::kVq:
      return vq_activation_floats(largest_vq(config), window);
    case TrainingStageKind::kText:
      return text_activation_floats(config.text);
    case TrainingStageKind::kGpt:
      return gpt_activation_floats_per_sample(config);
  }
  return 0;
}

double gib(u64 bytes) {
  return static_cast<double>(bytes) / (1024.0 * 1024.0 * 1024.0);
}

}  // namespace

u64 vq_parameter_count(const VqConfig& c) {
  const u64 w = static_cast<u64>(c.width), d = static_cast<u64>(c.input_dim);
  const u64 code = static_cast<u64>(c.code_dim);
  const u64 resnet =
      static_cast<u64>(c.depth) * (conv_parameters(w, w, 3) + conv_parameters(w, w, 1));
  const u64 stages = static_cast<u64>(c.down_t);
  const u64 encoder = conv_parameters(d, w, 3) + stages * (conv_parameters(w, w, 4) + resnet) +
                      conv_parameters(w, code, 3);
  const u64 decoder = conv_parameters(code, w, 3) + stages * (resnet + conv_parameters(w, w, 3)) +
                      conv_parameters(w, w, 3) + conv_parameters(w, d, 3);
  return encoder + decoder;
}

u64 text_encoder_parameter_count(const TextEncoderConfig& c) {
  const u64 w = static_cast<u64>(c.width);
  const u64 block = 2 * 2 * w + (3 * w * w + 3 * w) + linear_parameters(w, w) +
                    linear_parameters(w, 4 * w) + linear_parameters(4 * w, w);
  return static_cast<u64>(c.vocab_size) * w + static_cast<u64>(c.context_length) * w +
         static_cast<u64>(c.layers) * block + 2 * w + w * static_cast<u64>(c.output_dim);
}

u64 gpt_parameter_count(const GptConfig& c) {
  const u64 e = static_cast<u64>(c.embed_dim), k = static_cast<u64>(c.codebook_size);
  const u64 input = c.plain_token_embedding
                        ? (k + 2) * e
                        : linear_parameters(static_cast<u64>(c.code_dim), e) + 2 * e;
  const u64 base = input + linear_parameters(static_cast<u64>(c.condition_dim), e) +
                   static_cast<u64>(c.base_layers) * gpt_block_parameters(c);
  const u64 branch = static_cast<u64>(c.branch_layers) * gpt_block_parameters(c) + 2 * e +
                     linear_parameters(e, k + 1, /*bias=*/false);
  return base + branch_count(c) * branch;
}

u64 consistency_parameter_count(int codebook_size, const ConsistencyConfig& c) {
  const u64 classes = static_cast<u64>(codebook_size) + 1, h = static_cast<u64>(c.hidden_dim);
  const u64 directions = c.bidirectional ? 2 : 1;
  const u64 gru = directions * (2 * 3 * h * h + 2 * 3 * h);
  const u64 extractor = linear_parameters(2 * classes, h) + gru +
                        linear_parameters(directions * h, static_cast<u64>(c.feature_dim));
  return 3 * extractor;
}

ParameterCounts stage_parameter_counts(const ModelConfig& config, TrainingStageKind stage) {
  ParameterCounts counts;
  switch (stage) {
    case TrainingStageKind::kVq:
      counts.trainable = largest_vq_parameters(config);
      counts.frozen = codebook_floats(largest_vq(config));
      break;
    case TrainingStageKind::kText:
      counts.trainable = text_encoder_parameter_count(config.text) +
                         linear_parameters(static_cast<u64>(config.body.code_dim),
                                           static_cast<u64>(config.text.output_dim));
      counts.frozen = vq_parameter_count(config.body) + codebook_floats(config.body);
      break;
    case TrainingStageKind::kGpt: {
      counts.trainable = gpt_parameter_count(config.gpt);
      if (consistency_applies(config)) {
        counts.trainable +=
            consistency_parameter_count(config.gpt.codebook_size, config.consistency);
      }
      const u64 text = text_encoder_parameter_count(config.text);
      (config.text.trainable ? counts.trainable : counts.frozen) += text;
      // Positions table, the body codebook buffer, and the frozen experts it tokenises with.
      counts.frozen +=
          static_cast<u64>(config.gpt.block_size) * static_cast<u64>(config.gpt.embed_dim) +
          static_cast<u64>(config.gpt.codebook_size) * static_cast<u64>(config.gpt.code_dim);
      for (const VqConfig* v : {&config.body, &config.hand, &config.face}) {
        counts.frozen += vq_parameter_count(*v) + codebook_floats(*v);
      }
      break;
    }
  }
  return counts;
}

StepMemoryEstimate estimate_step_memory(const ModelConfig& config, TrainingStageKind stage) {
  const ParameterCounts counts = stage_parameter_counts(config, stage);
  const double batch = static_cast<double>(std::max(config.optim.batch_size, 0));
  StepMemoryEstimate estimate;
  estimate.parameter_bytes = kFloatBytes * (kCopiesPerTrainable * counts.trainable + counts.frozen);
  double activations = batch * static_cast<double>(activation_floats_per_sample(config, stage));
  if (stage == TrainingStageKind::kGpt) activations += consistency_batch_floats(config, batch);
  if (stage == TrainingStageKind::kText) activations += 4.0 * batch * batch;  // InfoNCE scores
  estimate.activation_bytes = saturated_bytes(activations);
  return estimate;
}

Status check_step_fits_memory(const ModelConfig& config, TrainingStageKind stage,
                              std::uint64_t available_bytes) {
  if (available_bytes == 0) return Status::success();
  const StepMemoryEstimate estimate = estimate_step_memory(config, stage);
  if (estimate.total() <= available_bytes) return Status::success();
  // The largest batch that fits, found by halving (activations grow at least linearly).
  ModelConfig smaller = config;
  while (smaller.optim.batch_size > 1 &&
         estimate_step_memory(smaller, stage).total() > available_bytes) {
    smaller.optim.batch_size /= 2;
  }
  const bool any_fits = estimate_step_memory(smaller, stage).total() <= available_bytes;
  const char* stage_name = training_stage_kind_name(stage);
  if (!any_fits) {
    return Status::error(StatusCode::kOutOfMemory,
                         "config key 'optim.batch_size' (%d): a %s step needs about %.1f GiB, "
                         "%.1f GiB is available, and even batch 1 does not fit: make the %s "
                         "smaller",
                         config.optim.batch_size, stage_name, gib(estimate.total()),
                         gib(available_bytes), stage_name);
  }
  return Status::error(StatusCode::kOutOfMemory,
                       "config key 'optim.batch_size' (%d): a %s step needs about %.1f GiB "
                       "(estimated), %.1f GiB is available; batch %d would fit",
                       config.optim.batch_size, stage_name, gib(estimate.total()),
                       gib(available_bytes), smaller.optim.batch_size);
}

}  // namespace t2mx::models
