// Consistency learning (§3.3): the joint-space gradient reaches the GPT branches, is exactly zero
// for samples lacking a modality of a pair, the InfoNCE matches a hand computation and averages
// per sample as eq. (7), a sample's feature does not depend on the rest of its batch, the switch
// turns it off, and a few steps lower it.
#include <gtest/gtest.h>

#include <cmath>

#include <torch/torch.h>

#include "tests/models/tiny_gpt_config.h"
#include "training/models/consistency.h"

namespace t2mx::models {
namespace {

ConsistencyConfig tiny_consistency() {
  ConsistencyConfig c;
  c.hidden_dim = 8;
  c.feature_dim = 6;
  return c;
}

GptTargets batch_targets(const GptConfig& c) {
  torch::manual_seed(7);
  GptTargets t;
  t.body = torch::randint(c.codebook_size, {4, 6}, torch::kLong);
  t.hand = torch::randint(c.codebook_size, {4, 6}, torch::kLong);
  t.face = torch::randint(c.codebook_size, {4, 6}, torch::kLong);
  for (torch::Tensor* x : {&t.body, &t.hand, &t.face}) {
    x->select(1, 4).fill_(c.codebook_size);
    x->select(1, 5).fill_(c.codebook_size + 1);
  }
  t.hand_mask = torch::tensor({true, true, false, true});
  t.face_mask = torch::tensor({true, false, false, true});
  return t;
}

TEST(Consistency, GradientReachesBranchesAndIsZeroForSamplesLackingAModality) {
  torch::manual_seed(1);
  const GptConfig g = tiny_gpt();
  const ConsistencyConfig c = tiny_consistency();
  MultiIndexGpt gpt(g);
  ConsistencyExtractors extractors(g.codebook_size, c);
  const GptTargets targets = batch_targets(g);
  GptLogits logits = gpt(torch::randn({4, 5}), targets.body.slice(1, 0, 5));
  logits.body.retain_grad();
  logits.hand.retain_grad();
  logits.face.retain_grad();
  const ConsistencyLoss loss = consistency_loss(c, extractors, logits, targets, 7);
  loss.total.backward();
  for (GptBranch branch : {gpt->trans_head, gpt->trans_head_hand, gpt->trans_head_face}) {
    EXPECT_GT(branch->head->weight.grad().abs().max().item<float>(), 0.0f);
  }
  EXPECT_GT(gpt->trans_base->cond_emb->weight.grad().abs().max().item<float>(), 0.0f);
  const auto max_grad = [](const torch::Tensor& t, int b) {
    return t.grad()[b].abs().max().item<float>();
  };
  // Sample 2 has neither hand nor face: no pair, no gradient anywhere.
  EXPECT_EQ(max_grad(logits.body, 2), 0.0f);
  EXPECT_EQ(max_grad(logits.hand, 2), 0.0f);
  EXPECT_EQ(max_grad(logits.face, 2), 0.0f);
  // Sample 1 has a hand but no face.
  EXPECT_EQ(max_grad(logits.face, 1), 0.0f);
  EXPECT_GT(max_grad(logits.hand, 1), 0.0f);
  EXPECT_GT(max_grad(logits.body, 1), 0.0f);
  // PAD positions carry no loss.
  EXPECT_EQ(logits.hand.grad().select(1, 5).abs().max().item<float>(), 0.0f);
}

TEST(Consistency, InfoNceMatchesAHandComputation) {
  // Two samples, one position; e1 = (1, 0), (0, 1); e2 = (0.6, 0.8), (0, 1); temperature 0.5.
  const torch::Tensor e1 = torch::tensor({{{1.f, 0.f}}, {{0.f, 1.f}}});
  const torch::Tensor e2 = torch::tensor({{{0.6f, 0.8f}}, {{0.f, 1.f}}});
  const torch::Tensor valid = torch::ones({2, 1}, torch::kBool);
  // scores/T: s = [[1.2, 0], [1.6, 2]].
  const double r0 = -1.2 + std::log(std::exp(1.2) + std::exp(0.0));
  const double r1 = -2.0 + std::log(std::exp(1.6) + std::exp(2.0));
  const double c0 = -1.2 + std::log(std::exp(1.2) + std::exp(1.6));
  const double c1 = -2.0 + std::log(std::exp(0.0) + std::exp(2.0));
  const double expected = 0.5 * ((r0 + r1) / 2 + (c0 + c1) / 2);
  EXPECT_NEAR(symmetric_info_nce(e1, e2, valid, 0.5f).item<float>(), expected, 1e-5);
  // With sample 1 invalid, sample 0 has no negatives: the loss is 0.
  const torch::Tensor only_first = torch::tensor({{true}, {false}});
  EXPECT_NEAR(symmetric_info_nce(e1, e2, only_first, 0.5f).item<float>(), 0.0, 1e-6);
}

// Eq. (7) is one motion's loss, 1/(T+1) sum_t: a batch averages each sample's positions first,
// so a long motion weighs as much as a short one (not as much as its number of positions).
TEST(Consistency, InfoNceIsTheMeanOverSamplesOfEachSamplesPositionMean) {
  torch::manual_seed(11);
  const auto unit = [](const torch::Tensor& t) {
    return torch::nn::functional::normalize(t,
                                            torch::nn::functional::NormalizeFuncOptions().dim(-1));
  };
  const torch::Tensor e1 = unit(torch::randn({3, 4, 5})), e2 = unit(torch::randn({3, 4, 5}));
  // Sample 0 is valid at one position, samples 1 and 2 at all four.
  const torch::Tensor valid =
      torch::tensor({1, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1}, torch::kBool).view({3, 4});
  const float temperature = 0.3f;
  // The row loss of anchor `i` at position `t` of one direction, by hand.
  const auto row = [&](const torch::Tensor& a, const torch::Tensor& b, int i, int t) {
    double denominator = 0.0, own = 0.0;
    for (int j = 0; j < 3; ++j) {
      if (!valid[j][t].item<bool>()) continue;
      const double score = (a[i][t] * b[j][t]).sum().item<double>() / temperature;
      denominator += std::exp(score);
      if (j == i) own = score;
    }
    return std::log(denominator) - own;
  };
  double per_sample[2] = {0.0, 0.0}, per_pair[2] = {0.0, 0.0};
  int pairs = 0;
  for (int direction = 0; direction < 2; ++direction) {
    const torch::Tensor& a = direction == 0 ? e1 : e2;
    const torch::Tensor& b = direction == 0 ? e2 : e1;
    for (int i = 0; i < 3; ++i) {
      double sum = 0.0;
      int count = 0;
      for (int t = 0; t < 4; ++t) {
        if (!valid[i][t].item<bool>()) continue;
        const double r = row(a, b, i, t);
        sum += r;
        per_pair[direction] += r;
        ++count;
        if (direction == 0) ++pairs;
      }
      per_sample[direction] += sum / count / 3.0;
    }
  }
  const double expected = 0.5 * (per_sample[0] + per_sample[1]);
  const double pair_mean = 0.5 * (per_pair[0] + per_pair[1]) / pairs;
  ASSERT_GT(std::abs(expected - pair_mean), 1e-3);  // the two averages really differ here
  EXPECT_NEAR(symmetric_info_nce(e1, e2, valid, temperature).item<double>(), expected, 1e-5);
}

// The bidirectional extractor reads packed sequences: a sample's feature is the same alone and
// beside a longer sample (whose length makes the batch pad it); so is a forward extractor's.
TEST(Consistency, SampleFeatureDoesNotChangeWhenALongerSampleJoinsTheBatch) {
  for (const bool bidirectional : {true, false}) {
    SCOPED_TRACE(bidirectional ? "bidirectional" : "forward");
    torch::manual_seed(9);
    ConsistencyConfig c = tiny_consistency();
    c.bidirectional = bidirectional;
    TokenFeatureExtractor extractor(7, c);
    const torch::Tensor short_sample = torch::rand({1, 3, 14});
    const torch::Tensor alone = extractor(short_sample, torch::tensor({3}, torch::kLong));
    // In a batch of length 8 the short sample is padded (with zeros, as extractor_input pads).
    torch::Tensor batch = torch::zeros({2, 8, 14});
    batch[0].slice(0, 0, 3).copy_(short_sample[0]);
    batch[1] = torch::rand({8, 14});
    const torch::Tensor together = extractor(batch, torch::tensor({3, 8}, torch::kLong));
    EXPECT_LT((together[0].slice(0, 0, 3) - alone[0]).abs().max().item<float>(), 1e-6f);
    // The longer sample's own feature is the same as when it is alone, too.
    const torch::Tensor long_alone =
        extractor(batch.slice(0, 1, 2), torch::tensor({8}, torch::kLong));
    EXPECT_LT((together[1] - long_alone[0]).abs().max().item<float>(), 1e-6f);
    if (bidirectional) {
      // Read unpacked, the padded tail does reach the short sample (what packing prevents).
      const torch::Tensor unpacked = extractor(batch);
      EXPECT_GT((unpacked[0].slice(0, 0, 3) - alone[0]).abs().max().item<float>(), 1e-4f);
    }
  }
}

TEST(Consistency, ExtractorInputIsOneHotOfArgmaxThenProbabilities) {
  ConsistencyConfig c = tiny_consistency();
  const torch::Tensor logits = torch::tensor({{{0.f, 3.f, 1.f}, {2.f, 0.f, 0.f}}});
  const torch::Tensor targets = torch::tensor({{2, 3}}, torch::kLong);  // 3 = PAD here
  const torch::Tensor input = extractor_input(c, logits, targets, 3);
  EXPECT_TRUE(torch::equal(input[0][0].slice(0, 0, 3), torch::tensor({0.f, 1.f, 0.f})));
  EXPECT_TRUE(torch::equal(input[0][1], torch::zeros({6})));  // PAD position
  EXPECT_TRUE(torch::allclose(input[0][0].slice(0, 3), torch::softmax(logits[0][0], -1)));
  c.one_hot = ConsistencyOneHot::kGroundTruth;
  EXPECT_TRUE(torch::equal(extractor_input(c, logits, targets, 3)[0][0].slice(0, 0, 3),
                           torch::tensor({0.f, 0.f, 1.f})));
}

// A one-direction extractor's e_t reads tokens <= t only (what streaming can check); one that
// reads both directions sees the whole sequence.
TEST(Consistency, OneDirectionFeatureAtAPositionIgnoresLaterPositions) {
  for (const bool bidirectional : {false, true}) {
    torch::manual_seed(5);
    ConsistencyConfig c = tiny_consistency();
    c.bidirectional = bidirectional;
    TokenFeatureExtractor extractor(7, c);
    const torch::Tensor input = torch::rand({1, 6, 14});
    torch::Tensor changed = input.clone();
    changed[0][4] = torch::rand({14});
    const torch::Tensor a = extractor(input), b = extractor(changed);
    ASSERT_EQ(a.size(-1), c.feature_dim);
    const float before = (a.slice(1, 0, 4) - b.slice(1, 0, 4)).abs().max().item<float>();
    const float at = (a[0][4] - b[0][4]).abs().max().item<float>();
    EXPECT_GT(at, 0.0f);
    if (bidirectional) {
      EXPECT_GT(before, 0.0f);
    } else {
      EXPECT_EQ(before, 0.0f);
    }
  }
}

TEST(Consistency, SwitchedOffFinalLossIsTheGptLoss) {
  torch::manual_seed(2);
  const GptConfig g = tiny_gpt();
  ConsistencyConfig c = tiny_consistency();
  MultiIndexGpt gpt(g);
  ConsistencyExtractors extractors(g.codebook_size, c);
  const GptTargets targets = batch_targets(g);
  const GptLogits logits = gpt(torch::randn({4, 5}), targets.body.slice(1, 0, 5));
  const FinalLoss with = final_loss(g, c, &extractors, logits, targets);
  c.enabled = false;
  const FinalLoss without = final_loss(g, c, &extractors, logits, targets);
  EXPECT_GT(with.consistency.total.item<float>(), 0.0f);
  EXPECT_NEAR(with.total.item<float>(),
              with.gpt.total.item<float>() + with.consistency.total.item<float>(), 1e-5f);
  EXPECT_EQ(without.consistency.total.item<float>(), 0.0f);
  EXPECT_EQ(without.total.item<float>(), without.gpt.total.item<float>());
}

// At initialisation every sample's branch predicts nearly the same argmax and near-uniform
// probabilities, so the extractors see (almost) identical inputs and the loss sits at its
// uniform value log(n): the joint-space signal grows as the cross-entropy makes predictions
// sample-specific. The test therefore trains with the final loss, eq. (7), as the trainer does.
TEST(Consistency, AFewOptimiserStepsOfTheFinalLossLowerTheConsistencyLoss) {
  torch::manual_seed(3);
  const GptConfig g = tiny_gpt();
  const ConsistencyConfig c = tiny_consistency();
  MultiIndexGpt gpt(g);
  gpt->trans_base->set_body_codebook(torch::randn({6, 4}));
  ConsistencyExtractors extractors(g.codebook_size, c);
  const GptTargets targets = batch_targets(g);
  const torch::Tensor text = torch::randn({4, 5});
  std::vector<torch::Tensor> parameters = gpt->parameters();
  for (const auto& p : extractors->parameters()) parameters.push_back(p);
  torch::optim::AdamW optimizer(parameters, torch::optim::AdamWOptions(5e-3));
  float first = 0.0f, last = 0.0f;
  for (int step = 0; step < 60; ++step) {
    const FinalLoss loss =
        final_loss(g, c, &extractors, gpt(text, targets.body.slice(1, 0, 5)), targets);
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
    if (step == 0) first = loss.consistency.total.item<float>();
    last = loss.consistency.total.item<float>();
  }
  EXPECT_LT(last, 0.5f * first) << first << " -> " << last;
}

}  // namespace
}  // namespace t2mx::models
