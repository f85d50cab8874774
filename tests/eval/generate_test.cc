// Host generation with a tiny, seeded-random model (no training): token lists of equal length
// that never contain END, decoded features of the expected shape, seeded determinism, and a batch
// that gives each caption what it gets alone.
#include "training/eval/generate.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "runtime/text/clip_vocabulary_file.h"
#include "training/train/caption_tokens.h"

namespace t2mx::eval {
namespace {

TrainedModels tiny_models() {
  torch::manual_seed(3);
  models::ModelConfig c = models::small_config();
  for (models::VqConfig* v : {&c.body, &c.hand, &c.face}) {
    v->width = 16;
    v->code_dim = 16;
    v->codebook_size = 32;
    v->depth = 1;
  }
  c.text.width = 32;
  c.text.layers = 1;
  c.text.heads = 2;
  c.text.output_dim = 32;
  c.gpt.codebook_size = 32;
  c.gpt.code_dim = 16;
  c.gpt.condition_dim = 32;
  c.gpt.embed_dim = 32;
  c.gpt.heads = 2;
  c.gpt.base_layers = 1;
  c.gpt.branch_layers = 1;
  c.gpt.block_size = 17;
  TrainedModels m;
  m.config = c;
  m.text = models::ClipTextEncoder(c.text);
  m.gpt = models::MultiIndexGpt(c.gpt);
  const int dims[3] = {260, 180, 56};
  for (int i = 0; i < 3; ++i) {
    m.vq[i] = models::VqVae(c.vq(static_cast<models::Modality>(i)));
    m.norm[i] = train::FeatureNormalizer(dims[i]);
    m.vq[i]->eval();
  }
  m.gpt->trans_base->set_body_codebook(m.vq[0]->quantizer->codebook);
  m.text->eval();
  m.gpt->eval();
  return m;
}

text::ClipTokenizer tokenizer() {
  auto t = text::load_clip_tokenizer(train::default_clip_merges_path());
  EXPECT_TRUE(t.ok());
  return std::move(t).value();
}

TEST(Generate, TokensAndFeaturesHaveConsistentShapesAndNoEnd) {
  TrainedModels m = tiny_models();
  text::ClipTokenizer tok = tokenizer();
  GenerationOptions options;
  options.seed = 4;
  auto motion = generate_motion(m, tok, "a person waves the left arm", options);
  ASSERT_TRUE(motion.ok()) << motion.status().message();
  const GeneratedMotion& g = motion.value();
  ASSERT_FALSE(g.body_tokens.empty());
  EXPECT_LE(g.body_tokens.size(), 16u);
  EXPECT_EQ(g.hand_tokens.size(), g.body_tokens.size());
  EXPECT_EQ(g.face_tokens.size(), g.body_tokens.size());
  for (auto list : {&g.body_tokens, &g.hand_tokens, &g.face_tokens})
    for (std::int64_t t : *list) {
      EXPECT_GE(t, 0);
      EXPECT_LT(t, 32);  // codes only: END (32) never reaches the decoders
    }
  EXPECT_EQ(g.num_frames, static_cast<int>(g.body_tokens.size()) * 4);
  EXPECT_EQ(g.body.size(), static_cast<std::size_t>(g.num_frames) * 260);
  EXPECT_EQ(g.hand.size(), static_cast<std::size_t>(g.num_frames) * 180);
  EXPECT_EQ(g.face.size(), static_cast<std::size_t>(g.num_frames) * 56);
}

TEST(Generate, SameSeedSameMotionAndGreedyIgnoresSeed) {
  TrainedModels m = tiny_models();
  text::ClipTokenizer tok = tokenizer();
  GenerationOptions a;
  a.seed = 9;
  const auto first = generate_motion(m, tok, "a person jumps", a);
  const auto second = generate_motion(m, tok, "a person jumps", a);
  ASSERT_TRUE(first.ok() && second.ok());
  EXPECT_EQ(first.value().body_tokens, second.value().body_tokens);
  EXPECT_EQ(first.value().hand_tokens, second.value().hand_tokens);
  EXPECT_EQ(first.value().body, second.value().body);
  GenerationOptions greedy;
  greedy.sampling.greedy = true;
  greedy.seed = 1;
  const auto g1 = generate_motion(m, tok, "a person jumps", greedy);
  greedy.seed = 2;
  const auto g2 = generate_motion(m, tok, "a person jumps", greedy);
  ASSERT_TRUE(g1.ok() && g2.ok());
  EXPECT_EQ(g1.value().body_tokens, g2.value().body_tokens);
}

TEST(Generate, ABatchGivesEveryCaptionWhatItGetsAloneWhateverItsLength) {
  TrainedModels m = tiny_models();
  text::ClipTokenizer tok = tokenizer();
  const std::vector<std::string_view> captions = {"a person jumps", "a person waves the left arm",
                                                  "someone squats and frowns", "a person jumps"};
  std::vector<GenerationOptions> options(captions.size());
  for (std::size_t i = 0; i < options.size(); ++i) options[i].seed = 20 + i;
  options[1].max_tokens = 3;  // one motion stops early: the others go on without it
  options[2].sampling.min_tokens = 12;
  auto batch = generate_motions(m, tok, captions, options);
  ASSERT_TRUE(batch.ok()) << batch.status().message();
  ASSERT_EQ(batch.value().size(), captions.size());
  std::size_t shortest = 1000, longest = 0;
  for (std::size_t i = 0; i < captions.size(); ++i) {
    auto alone = generate_motion(m, tok, captions[i], options[i]);
    ASSERT_TRUE(alone.ok());
    const GeneratedMotion& b = batch.value()[i];
    EXPECT_EQ(b.body_tokens, alone.value().body_tokens) << i;
    EXPECT_EQ(b.hand_tokens, alone.value().hand_tokens) << i;
    EXPECT_EQ(b.face_tokens, alone.value().face_tokens) << i;
    ASSERT_EQ(b.body.size(), alone.value().body.size()) << i;
    for (std::size_t k = 0; k < b.body.size(); ++k)
      ASSERT_NEAR(b.body[k], alone.value().body[k], 1e-5f) << i << " " << k;
    shortest = std::min(shortest, b.body_tokens.size());
    longest = std::max(longest, b.body_tokens.size());
  }
  EXPECT_EQ(batch.value()[1].body_tokens.size(), 3u);
  EXPECT_GE(batch.value()[2].body_tokens.size(), 12u);
  EXPECT_LT(shortest, longest);
  EXPECT_FALSE(generate_motions(m, tok, captions, {}).ok());  // lists of unequal length
}

}  // namespace
}  // namespace t2mx::eval
