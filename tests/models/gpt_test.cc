// Multi-indexing GPT: shapes of every variant, causality, eq. (4) masking (a missing modality
// gives exactly zero gradient to its branch), input corruption, and a few steps lowering the CE.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "tests/models/tiny_gpt_config.h"
#include "training/models/gpt.h"

namespace t2mx::models {
namespace {

// Targets (B, L): codes, END at `lengths[b]`, PAD after.
torch::Tensor make_targets(const GptConfig& c, const std::vector<int>& lengths, int64_t length,
                           int64_t seed) {
  torch::manual_seed(seed);
  const int64_t batch = static_cast<int64_t>(lengths.size());
  torch::Tensor t = torch::randint(c.codebook_size, {batch, length}, torch::kLong);
  for (int64_t b = 0; b < batch; ++b) {
    t[b][lengths[b]] = c.codebook_size;
    if (lengths[b] + 1 < length) t[b].slice(0, lengths[b] + 1).fill_(c.codebook_size + 1);
  }
  return t;
}

TEST(MultiIndexGpt, ShapesOfEveryVariant) {
  torch::manual_seed(0);
  GptConfig multi = tiny_gpt();
  GptConfig body_only = tiny_gpt();
  body_only.hand_branch = body_only.face_branch = false;
  GptConfig plain = body_only;
  plain.plain_token_embedding = true;
  const torch::Tensor text = torch::randn({3, 5});
  const torch::Tensor tokens = torch::randint(8, {3, 7}, torch::kLong);  // codes, END, PAD
  for (const GptConfig& c : {multi, body_only, plain}) {
    MultiIndexGpt gpt(c);
    const GptLogits out = gpt(text, tokens);
    EXPECT_EQ(out.body.sizes(), torch::IntArrayRef({3, 8, 7}));
    EXPECT_EQ(out.hand.defined(), c.hand_branch);
    EXPECT_EQ(out.face.defined(), c.face_branch);
    if (out.hand.defined()) {
      EXPECT_EQ(out.hand.sizes(), torch::IntArrayRef({3, 8, 7}));
    }
    EXPECT_EQ(gpt(text, tokens.slice(1, 0, 0)).body.sizes(), torch::IntArrayRef({3, 1, 7}));
  }
}

TEST(MultiIndexGpt, CodebookInputUsesTheFrozenCodebookAndLearnedEndPad) {
  torch::manual_seed(1);
  MultiIndexGpt gpt(tiny_gpt());
  const torch::Tensor codebook = torch::randn({6, 4});
  gpt->trans_base->set_body_codebook(codebook);
  const torch::Tensor tokens = torch::tensor({{2, 6, 7}}, torch::kLong);
  const torch::Tensor embedded = gpt->trans_base->embed_tokens(tokens);
  EXPECT_TRUE(torch::allclose(embedded[0][0], gpt->trans_base->code_proj(codebook[2])));
  EXPECT_TRUE(torch::allclose(embedded[0][1], gpt->trans_base->special_emb[0]));
  EXPECT_TRUE(torch::allclose(embedded[0][2], gpt->trans_base->special_emb[1]));
  EXPECT_FALSE(gpt->trans_base->body_codebook.requires_grad());
}

TEST(MultiIndexGpt, OutputsDependOnlyOnPastTokens) {
  torch::manual_seed(2);
  MultiIndexGpt gpt(tiny_gpt());
  gpt->eval();
  gpt->trans_base->set_body_codebook(torch::randn({6, 4}));
  const torch::Tensor text = torch::randn({1, 5});
  const torch::Tensor tokens = torch::tensor({{1, 2, 3, 4, 5}}, torch::kLong);
  torch::Tensor changed = tokens.clone();
  changed[0][3] = 0;  // input position 4
  const GptLogits a = gpt(text, tokens), b = gpt(text, changed);
  for (const auto& [x, y] : {std::pair{a.body, b.body}, {a.hand, b.hand}, {a.face, b.face}}) {
    EXPECT_TRUE(torch::equal(x.slice(1, 0, 4), y.slice(1, 0, 4)));
    EXPECT_FALSE(torch::allclose(x.slice(1, 4), y.slice(1, 4)));
  }
}

TEST(GptLoss, MissingModalityContributesExactlyZeroGradientToItsBranch) {
  torch::manual_seed(3);
  const GptConfig c = tiny_gpt();
  MultiIndexGpt gpt(c);
  const torch::Tensor text = torch::randn({3, 5});
  GptTargets targets;
  targets.body = make_targets(c, {5, 3, 2}, 7, 10);
  targets.hand = make_targets(c, {5, 3, 2}, 7, 11);
  targets.face = make_targets(c, {5, 3, 2}, 7, 12);
  targets.hand_mask = torch::tensor({true, false, true});
  targets.face_mask = torch::tensor({false, false, false});
  GptLogits logits = gpt(text, targets.body.slice(1, 0, 6));
  logits.hand.retain_grad();
  const GptLoss loss = gpt_loss(c, logits, targets);
  loss.total.backward();
  EXPECT_EQ(logits.hand.grad()[1].abs().max().item<float>(), 0.0f);
  EXPECT_GT(logits.hand.grad()[0].abs().max().item<float>(), 0.0f);
  EXPECT_EQ(loss.face.item<float>(), 0.0f);
  for (const auto& p : gpt->trans_head_face->parameters()) {
    EXPECT_TRUE(!p.grad().defined() || p.grad().abs().max().item<float>() == 0.0f);
  }
  EXPECT_GT(gpt->trans_head_hand->head->weight.grad().abs().max().item<float>(), 0.0f);
  // The hand term is the mean of the per-sample CE over the two samples that have a hand.
  const torch::Tensor per_sample = per_sample_cross_entropy(logits.hand, targets.hand, 7);
  EXPECT_NEAR(loss.hand.item<float>(), (per_sample[0] + per_sample[2]).item<float>() / 2, 1e-5f);
}

TEST(GptLoss, CrossEntropyIgnoresPadAndAveragesEachSamplesTargets) {
  const torch::Tensor logits = torch::randn({1, 4, 7});
  const torch::Tensor targets = torch::tensor({{3, 6, 7, 7}}, torch::kLong);  // code, END, PAD
  const torch::Tensor expected =
      (torch::cross_entropy_loss(logits[0].slice(0, 0, 2), targets[0].slice(0, 0, 2)));
  EXPECT_NEAR(per_sample_cross_entropy(logits, targets, 7)[0].item<float>(), expected.item<float>(),
              1e-5f);
}

TEST(GptLoss, CorruptionKeepsEndAndPadAndReplacesAboutOneMinusPkeep) {
  torch::manual_seed(4);
  torch::Tensor tokens = torch::randint(6, {100, 100}, torch::kLong);
  tokens.select(1, 98).fill_(6);
  tokens.select(1, 99).fill_(7);
  EXPECT_TRUE(torch::equal(corrupt_input_tokens(tokens, 1.0f, 6), tokens));
  const torch::Tensor all = corrupt_input_tokens(tokens, 0.0f, 6);
  EXPECT_TRUE(torch::equal(all.select(1, 98), tokens.select(1, 98)));
  EXPECT_TRUE(torch::equal(all.select(1, 99), tokens.select(1, 99)));
  EXPECT_LT(all.slice(1, 0, 98).max().item<int64_t>(), 6);
  const torch::Tensor half = corrupt_input_tokens(tokens, 0.5f, 6);
  // Kept = pkeep + (1 - pkeep) / K by chance.
  const float same =
      (half.slice(1, 0, 98) == tokens.slice(1, 0, 98)).to(torch::kFloat).mean().item<float>();
  EXPECT_NEAR(same, 0.5f + 0.5f / 6.0f, 0.03f);
}

TEST(GptLoss, AFewOptimiserStepsLowerEachBranchsCrossEntropy) {
  torch::manual_seed(5);
  const GptConfig c = tiny_gpt();
  MultiIndexGpt gpt(c);
  gpt->trans_base->set_body_codebook(torch::randn({6, 4}));
  const torch::Tensor text = torch::randn({4, 5});
  GptTargets targets;
  targets.body = make_targets(c, {6, 4, 3, 5}, 8, 20);
  targets.hand = make_targets(c, {6, 4, 3, 5}, 8, 21);
  targets.face = make_targets(c, {6, 4, 3, 5}, 8, 22);
  targets.hand_mask = torch::tensor({true, true, false, true});
  targets.face_mask = torch::tensor({true, false, true, true});
  torch::optim::AdamW optimizer(gpt->parameters(), torch::optim::AdamWOptions(1e-2));
  GptLoss first, last;
  for (int step = 0; step < 30; ++step) {
    const GptLoss loss = gpt_loss(c, gpt(text, targets.body.slice(1, 0, 7)), targets);
    optimizer.zero_grad();
    loss.total.backward();
    optimizer.step();
    if (step == 0) first = loss;
    last = loss;
  }
  EXPECT_LT(last.body.item<float>(), 0.5f * first.body.item<float>());
  EXPECT_LT(last.hand.item<float>(), 0.5f * first.hand.item<float>());
  EXPECT_LT(last.face.item<float>(), 0.5f * first.face.item<float>());
}

}  // namespace
}  // namespace t2mx::models
