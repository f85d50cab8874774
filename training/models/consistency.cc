// GRU token-feature extractors and the joint-space contrastive loss, eq. (6)-(7).
#include "training/models/consistency.h"

namespace t2mx::models {
namespace {

namespace F = torch::nn::functional;

torch::Tensor all_samples(const torch::Tensor& mask, int64_t batch, const torch::Device& device) {
  if (mask.defined()) return mask.to(torch::kBool);
  return torch::ones({batch}, torch::TensorOptions().dtype(torch::kBool).device(device));
}

}  // namespace

TokenFeatureExtractorImpl::TokenFeatureExtractorImpl(int classes, const ConsistencyConfig& c) {
  input_emb = register_module("input_emb", torch::nn::Linear(2 * classes, c.hidden_dim));
  gru = register_module("gru", torch::nn::GRU(torch::nn::GRUOptions(c.hidden_dim, c.hidden_dim)
                                                  .batch_first(true)
                                                  .bidirectional(c.bidirectional)));
  const int directions = c.bidirectional ? 2 : 1;
  output = register_module("output", torch::nn::Linear(directions * c.hidden_dim, c.feature_dim));
}

torch::Tensor TokenFeatureExtractorImpl::forward(const torch::Tensor& inputs,
                                                 const torch::Tensor& lengths) {
  const torch::Tensor embedded = input_emb(inputs);
  torch::Tensor hidden;
  if (lengths.defined() && gru->options.bidirectional()) {
    // Packed: the backward direction of each sample starts at its own last position.
    namespace rnn = torch::nn::utils::rnn;
    const torch::Tensor cpu_lengths = lengths.to(torch::kCPU, torch::kLong).clamp_min(1);
    const rnn::PackedSequence packed =
        rnn::pack_padded_sequence(embedded, cpu_lengths, /*batch_first=*/true,
                                  /*enforce_sorted=*/false);
    hidden =
        std::get<0>(rnn::pad_packed_sequence(std::get<0>(gru->forward_with_packed_input(packed)),
                                             /*batch_first=*/true, /*padding_value=*/0.0,
                                             /*total_length=*/inputs.size(1)));
  } else {
    hidden = std::get<0>(gru(embedded));
  }
  return F::normalize(output(hidden), F::NormalizeFuncOptions().dim(-1));
}

ConsistencyExtractorsImpl::ConsistencyExtractorsImpl(int codebook_size,
                                                     const ConsistencyConfig& config) {
  const int classes = codebook_size + 1;
  body_extractor = register_module("body_extractor", TokenFeatureExtractor(classes, config));
  hand_extractor = register_module("hand_extractor", TokenFeatureExtractor(classes, config));
  face_extractor = register_module("face_extractor", TokenFeatureExtractor(classes, config));
}

torch::Tensor extractor_input(const ConsistencyConfig& config, const torch::Tensor& logits,
                              const torch::Tensor& targets, int pad) {
  const int64_t classes = logits.size(-1);
  const torch::Tensor probabilities = torch::softmax(logits, -1);
  torch::Tensor token =
      config.one_hot == ConsistencyOneHot::kGroundTruth ? targets : logits.detach().argmax(-1);
  const torch::Tensor present = (targets != pad).unsqueeze(-1).to(logits.dtype());
  const torch::Tensor one_hot = F::one_hot(token.clamp(0, classes - 1), classes).to(logits.dtype());
  // PAD positions read zeros: a bidirectional GRU would otherwise carry their (meaningless)
  // probabilities, and gradient, into the valid positions.
  return torch::cat({one_hot, probabilities}, -1) * present;
}

torch::Tensor symmetric_info_nce(const torch::Tensor& e1, const torch::Tensor& e2,
                                 const torch::Tensor& valid, float temperature) {
  const int64_t batch = e1.size(0), length = e1.size(1);
  // (L, B, B): at each position, scores of sample i's e1 against sample j's e2.
  const torch::Tensor a = e1.transpose(0, 1), b = e2.transpose(0, 1);
  const torch::Tensor scores = a.matmul(b.transpose(1, 2)) / temperature;
  const torch::Tensor column_valid = valid.t().unsqueeze(1);                // (L, 1, B)
  const torch::Tensor rows = valid.t().reshape({-1}).nonzero().view({-1});  // valid (t, i)
  if (rows.numel() == 0) return (e1.sum() + e2.sum()) * 0.0;
  const torch::Tensor targets =
      torch::arange(batch, rows.options()).repeat({length}).index_select(0, rows);
  // Eq. (7) per sample: row (t, i) weighs 1 / (valid positions of sample i), and the samples
  // with any valid position count once each.
  const torch::Tensor positions_per_sample = valid.sum(1).to(e1.dtype());  // (B)
  const torch::Tensor row_weight =
      positions_per_sample.clamp_min(1.0).reciprocal().index_select(0, targets);
  const torch::Tensor samples = (positions_per_sample > 0).sum().to(e1.dtype());
  const auto direction = [&](const torch::Tensor& s) {
    // Invalid columns are filled (zero gradient) before rows are picked; a valid row always has
    // its own (valid) diagonal, so no row is all -inf.
    const torch::Tensor picked = s.masked_fill(column_valid.logical_not(), -INFINITY)
                                     .reshape({length * batch, batch})
                                     .index_select(0, rows);
    const torch::Tensor row_loss =
        F::cross_entropy(picked, targets, F::CrossEntropyFuncOptions().reduction(torch::kNone));
    return (row_loss * row_weight).sum() / samples;
  };
  return 0.5 * (direction(scores) + direction(scores.transpose(1, 2)));
}

ConsistencyLoss consistency_loss(const ConsistencyConfig& config, ConsistencyExtractors& extractors,
                                 const GptLogits& logits, const GptTargets& targets, int pad) {
  const int64_t batch = targets.body.size(0);
  const torch::Device device = targets.body.device();
  const torch::Tensor positions = targets.body != pad;  // (B, L)
  // Every branch's targets share the body's window (a prefix of L), so the body's length is
  // each sample's length for all three extractors (a sample without hand reads zeros there and
  // is masked out of its pairs).
  const torch::Tensor lengths = positions.sum(1);
  const torch::Tensor zero = torch::zeros({}, logits.body.options());
  ConsistencyLoss loss{zero, zero, zero, zero};

  const torch::Tensor e_body =
      extractors->body_extractor(extractor_input(config, logits.body, targets.body, pad), lengths);
  torch::Tensor e_hand, e_face;
  const bool has_hand = logits.hand.defined() && targets.hand.defined();
  const bool has_face = logits.face.defined() && targets.face.defined();
  if (has_hand) {
    e_hand = extractors->hand_extractor(extractor_input(config, logits.hand, targets.hand, pad),
                                        lengths);
  }
  if (has_face) {
    e_face = extractors->face_extractor(extractor_input(config, logits.face, targets.face, pad),
                                        lengths);
  }
  const torch::Tensor hand_mask = all_samples(targets.hand_mask, batch, device);
  const torch::Tensor face_mask = all_samples(targets.face_mask, batch, device);
  const auto pair_valid = [&](const torch::Tensor& samples) {
    return positions.logical_and(samples.unsqueeze(1));
  };
  // Eq. (6): L^t = l1 Lcl(e1, e2) + l2 Lcl(e1, e3) + l3 Lcl(e2, e3); eq. (7) averages over a
  // sample's t, then over the samples (symmetric_info_nce).
  if (has_hand) {
    loss.body_hand = symmetric_info_nce(e_body, e_hand, pair_valid(hand_mask), config.temperature);
  }
  if (has_face) {
    loss.body_face = symmetric_info_nce(e_body, e_face, pair_valid(face_mask), config.temperature);
  }
  if (has_hand && has_face) {
    loss.hand_face = symmetric_info_nce(
        e_hand, e_face, pair_valid(hand_mask.logical_and(face_mask)), config.temperature);
  }
  loss.total = config.lambda_body_hand * loss.body_hand + config.lambda_body_face * loss.body_face +
               config.lambda_hand_face * loss.hand_face;
  return loss;
}

FinalLoss final_loss(const GptConfig& gpt_config, const ConsistencyConfig& config,
                     ConsistencyExtractors* extractors, const GptLogits& logits,
                     const GptTargets& targets) {
  FinalLoss loss;
  loss.gpt = gpt_loss(gpt_config, logits, targets);
  if (config.enabled && extractors != nullptr && *extractors) {
    loss.consistency =
        consistency_loss(config, *extractors, logits, targets, gpt_config.codebook_size + 1);
  } else {
    const torch::Tensor zero = torch::zeros({}, logits.body.options());
    loss.consistency = ConsistencyLoss{zero, zero, zero, zero};
  }
  loss.total = loss.gpt.total + loss.consistency.total;
  return loss;
}

}  // namespace t2mx::models
