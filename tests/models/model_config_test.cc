// ModelConfig: named configurations hold the documented values, the key=value text round-trips
// every field, and malformed text is rejected with the key named.
#include <gtest/gtest.h>

#include <string>

#include "training/models/model_config.h"

namespace t2mx::models {
namespace {

TEST(ModelConfig, PaperConfigurationHasThePapersSizes) {
  const ModelConfig c = paper_config();
  EXPECT_EQ(c.body.codebook_size, 512);
  EXPECT_EQ(c.body.code_dim, 512);
  EXPECT_EQ(1 << c.body.down_t, 4);
  EXPECT_EQ(c.body.input_dim, 260);
  EXPECT_EQ(c.hand.input_dim, 180);
  EXPECT_EQ(c.face.input_dim, 56);
  EXPECT_FLOAT_EQ(c.body.velocity_alpha, 0.5f);
  EXPECT_FLOAT_EQ(c.hand.velocity_alpha, 0.0f);
  EXPECT_FLOAT_EQ(c.face.velocity_alpha, 0.0f);
  EXPECT_EQ(c.gpt.base_layers, 9);
  EXPECT_EQ(c.gpt.branch_layers, 9);
  EXPECT_EQ(c.gpt.embed_dim, 512);
  EXPECT_EQ(c.gpt.heads, 16);
  EXPECT_EQ(c.gpt.block_size, 129);  // condition + 128 tokens
  EXPECT_EQ(c.optim.batch_size, 256);
  EXPECT_FLOAT_EQ(c.optim.beta1, 0.5f);
  EXPECT_FLOAT_EQ(c.optim.beta2, 0.99f);
  EXPECT_TRUE(validate_config(c).is_ok());
}

TEST(ModelConfig, HumanMl3dConfigurationIsT2mGptsReleasedModel) {
  const ModelConfig c = humanml3d_config();
  EXPECT_EQ(c.body.input_dim, 263);
  EXPECT_FLOAT_EQ(c.fps, 20.0f);
  EXPECT_EQ(c.body.width, 512);
  EXPECT_EQ(c.gpt.embed_dim, 1024);
  EXPECT_EQ(c.gpt.block_size, 51);
  EXPECT_TRUE(c.gpt.plain_token_embedding);
  EXPECT_FALSE(c.gpt.hand_branch);
  EXPECT_FALSE(c.gpt.face_branch);
  EXPECT_EQ(c.body.velocity_begin, 4);
  EXPECT_EQ(c.body.velocity_end, 67);
  EXPECT_TRUE(validate_config(c).is_ok());
}

TEST(ModelConfig, EveryNamedConfigurationValidatesAndRoundTripsThroughText) {
  for (const char* name : {"paper", "small", "humanml3d"}) {
    Result<ModelConfig> config = named_config(name);
    ASSERT_TRUE(config.ok()) << name;
    EXPECT_TRUE(validate_config(config.value()).is_ok()) << name;
    const std::string text = config_to_text(config.value());
    Result<ModelConfig> back = config_from_text(text);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(config_to_text(back.value()), text) << name;
    EXPECT_EQ(back.value().name, name);
  }
}

TEST(ModelConfig, TextChangesExactlyTheFieldsItNames) {
  ModelConfig c = small_config();
  c.hand.padding = ConvPadding::kCausal;
  c.hand.causal_right_pad = 1;
  c.gpt.pkeep = 0.37f;
  c.consistency.one_hot = ConsistencyOneHot::kGroundTruth;
  c.consistency.enabled = false;
  c.consistency.bidirectional = !c.consistency.bidirectional;
  c.optim.gpt_steps = 123;
  Result<ModelConfig> back = config_from_text(config_to_text(c));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value().consistency.bidirectional, c.consistency.bidirectional);
  EXPECT_EQ(back.value().optim.gpt_steps, 123);
  EXPECT_EQ(back.value().optim.vq_steps, small_config().optim.vq_steps);
  EXPECT_EQ(back.value().hand.padding, ConvPadding::kCausal);
  EXPECT_EQ(back.value().hand.causal_right_pad, 1);
  EXPECT_EQ(back.value().body.padding, ConvPadding::kSymmetric);
  EXPECT_EQ(back.value().gpt.pkeep, 0.37f);
  EXPECT_EQ(back.value().consistency.one_hot, ConsistencyOneHot::kGroundTruth);
  EXPECT_FALSE(back.value().consistency.enabled);

  Result<ModelConfig> partial = config_from_text("# comment\n\ngpt.embed_dim = 64\n");
  ASSERT_TRUE(partial.ok());
  EXPECT_EQ(partial.value().gpt.embed_dim, 64);
  EXPECT_EQ(partial.value().gpt.heads, paper_config().gpt.heads);
}

TEST(ModelConfig, UnknownKeyOrBadValueIsRejectedWithTheKeyNamed) {
  Result<ModelConfig> unknown = config_from_text("gpt.embed_dimm=5\n");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(std::string(unknown.status().message()).find("gpt.embed_dimm"), std::string::npos);

  Result<ModelConfig> bad_int = config_from_text("body.width=12x\n");
  ASSERT_FALSE(bad_int.ok());
  EXPECT_NE(std::string(bad_int.status().message()).find("body.width"), std::string::npos);

  Result<ModelConfig> bad_enum = config_from_text("face.padding=left\n");
  ASSERT_FALSE(bad_enum.ok());
  EXPECT_NE(std::string(bad_enum.status().message()).find("face.padding"), std::string::npos);

  Result<ModelConfig> no_equals = config_from_text("gpt.heads 4\n");
  EXPECT_FALSE(no_equals.ok());
  EXPECT_FALSE(named_config("large").ok());
}

TEST(ModelConfig, ValidationNamesTheInconsistentField) {
  ModelConfig c = small_config();
  c.gpt.heads = 5;  // does not divide 128
  Status status = validate_config(c);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("gpt.heads"), std::string::npos);

  c = small_config();
  c.gpt.codebook_size = 100;
  status = validate_config(c);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("gpt.codebook_size"), std::string::npos);

  c = small_config();
  c.body.velocity_end = 300;
  EXPECT_FALSE(validate_config(c).is_ok());

  c = small_config();
  c.optim.text_steps = 0;
  status = validate_config(c);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("optim.text_steps"), std::string::npos);
}

}  // namespace
}  // namespace t2mx::models
