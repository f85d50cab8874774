// Host generation with a tiny, seeded-random model (no training): token lists of equal length
// that never contain END, decoded features of the expected shape, and seeded determinism.
#include "training/eval/generate.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace t2mx::eval
