// ModelConfig: named configurations hold the documented values, the key=value text round-trips
// every field, a text's name= / base= picks the base its keys override, malformed text and
// out-of-range values are rejected with the key named, and a batch that cannot fit in memory
// is refused naming optim.batch_size.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "training/models/memory_estimate.h"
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
  // §5.1: the experts with AdamW at lr 1e-4 (T2M-GPT's VQ betas), the GPT with (0.5, 0.99).
  EXPECT_FLOAT_EQ(c.optim.vq.learning_rate, 1e-4f);
  EXPECT_FLOAT_EQ(c.optim.vq.beta1, 0.9f);
  EXPECT_FLOAT_EQ(c.optim.vq.beta2, 0.99f);
  EXPECT_FLOAT_EQ(c.optim.gpt.beta1, 0.5f);
  EXPECT_FLOAT_EQ(c.optim.gpt.beta2, 0.99f);
  EXPECT_EQ(c.optim.vq.steps, 300000);
  EXPECT_EQ(c.optim.gpt.steps, 300000);
  EXPECT_TRUE(validate_config(c).is_ok());
}

TEST(ModelConfig, EachStageKeepsItsOwnOptimiserSettings) {
  const ModelConfig c = small_config();
  // The short schedule's measured choice: beta1 0.5 for the experts and text too (README).
  EXPECT_FLOAT_EQ(c.optim.vq.beta1, 0.5f);
  EXPECT_FLOAT_EQ(c.optim.text.beta1, 0.5f);
  EXPECT_FLOAT_EQ(c.optim.gpt.beta1, 0.5f);
  EXPECT_FLOAT_EQ(paper_config().optim.vq.beta1, 0.9f);
  EXPECT_EQ(c.optim.vq.steps, 2000);
  EXPECT_EQ(c.optim.text.steps, 600);
  EXPECT_EQ(c.optim.gpt.steps, 3500);
  EXPECT_EQ(&c.optim.stage(TrainingStageKind::kVq), &c.optim.vq);
  EXPECT_EQ(&c.optim.stage(TrainingStageKind::kGpt), &c.optim.gpt);
  // A key of one stage changes that stage only.
  Result<ModelConfig> back = config_from_text("name=small\noptim.vq.learning_rate=3e-5\n");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_FLOAT_EQ(back.value().optim.vq.learning_rate, 3e-5f);
  EXPECT_FLOAT_EQ(back.value().optim.gpt.learning_rate, c.optim.gpt.learning_rate);
  EXPECT_FLOAT_EQ(back.value().optim.text.learning_rate, c.optim.text.learning_rate);
}

TEST(ModelConfig, SmallConfigHoldsTheLongestSyntheticMotion) {
  // 300 frames (10 s at 30 fps) / 4 frames per token = 75 codes, + END = 76 targets.
  const ModelConfig c = small_config();
  EXPECT_EQ(c.gpt.block_size - 1, 300 / (1 << c.body.down_t));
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

TEST(ModelConfig, NameChoosesTheBaseThatTheKeysOverride) {
  // One key over `small` trains a small model, not a paper-size one logged as small.
  Result<ModelConfig> small = config_from_text("name=small\ngpt.heads=2\n");
  ASSERT_TRUE(small.ok()) << small.status().message();
  ModelConfig expected = small_config();
  expected.gpt.heads = 2;
  EXPECT_EQ(config_to_text(small.value()), config_to_text(expected));

  Result<ModelConfig> humanml3d = config_from_text("optim.batch_size=8\nname=humanml3d\n");
  ASSERT_TRUE(humanml3d.ok()) << humanml3d.status().message();
  EXPECT_FLOAT_EQ(humanml3d.value().fps, 20.0f);
  EXPECT_EQ(humanml3d.value().body.input_dim, 263);
  EXPECT_EQ(humanml3d.value().optim.batch_size, 8);

  // base= picks the base for a run with a name of its own.
  Result<ModelConfig> mine = config_from_text("base=small\nname=my_run\ngpt.embed_dim=64\n");
  ASSERT_TRUE(mine.ok()) << mine.status().message();
  EXPECT_EQ(mine.value().name, "my_run");
  EXPECT_EQ(mine.value().body.width, small_config().body.width);
  EXPECT_EQ(mine.value().gpt.embed_dim, 64);
  Result<ModelConfig> base_only = config_from_text("base=humanml3d\n");
  ASSERT_TRUE(base_only.ok());
  EXPECT_EQ(base_only.value().name, "humanml3d");

  // No name and no base: the paper's configuration.
  Result<ModelConfig> plain = config_from_text("gpt.heads=8\n");
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ(plain.value().name, "paper");
  EXPECT_EQ(plain.value().body.width, paper_config().body.width);
}

TEST(ModelConfig, NameOfItsOwnNeedsABaseUnlessEveryKeyIsSet) {
  Result<ModelConfig> partial = config_from_text("name=my_run\ngpt.heads=2\n");
  ASSERT_FALSE(partial.ok());
  const std::string message = partial.status().message();
  EXPECT_NE(message.find("'name'"), std::string::npos) << message;
  EXPECT_NE(message.find("base="), std::string::npos) << message;

  // A complete text (as checkpoints store it) needs no base.
  ModelConfig c = small_config();
  c.name = "my_run";
  c.gpt.heads = 2;
  Result<ModelConfig> complete = config_from_text(config_to_text(c));
  ASSERT_TRUE(complete.ok()) << complete.status().message();
  EXPECT_EQ(config_to_text(complete.value()), config_to_text(c));

  // A checkpoint written before the consistency pre-training keys existed still reads, with
  // the defaults that mean what it meant (no pre-training, extractors trained with the GPT).
  std::string older;
  std::istringstream lines(config_to_text(c));
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("consistency.pretrain_steps", 0) != 0 &&
        line.rfind("consistency.finetune", 0) != 0)
      older += line + "\n";
  Result<ModelConfig> old_file = config_from_text(older);
  ASSERT_TRUE(old_file.ok()) << old_file.status().message();
  EXPECT_EQ(old_file.value().consistency.pretrain_steps, 0);
  EXPECT_TRUE(old_file.value().consistency.finetune);
  // So does one of a run named after its base (small's default pre-trains now), while a short
  // config on that base takes the base's default.
  c.name = "small";
  older.clear();
  std::istringstream small_lines(config_to_text(c));
  for (std::string line; std::getline(small_lines, line);)
    if (line.rfind("consistency.pretrain_steps", 0) != 0) older += line + "\n";
  Result<ModelConfig> old_small = config_from_text(older);
  ASSERT_TRUE(old_small.ok()) << old_small.status().message();
  EXPECT_EQ(old_small.value().consistency.pretrain_steps, 0);
  Result<ModelConfig> short_small = config_from_text("base=small\nname=mine\n");
  ASSERT_TRUE(short_small.ok());
  EXPECT_EQ(short_small.value().consistency.pretrain_steps, 1000);

  Result<ModelConfig> bad_base = config_from_text("base=large\n");
  ASSERT_FALSE(bad_base.ok());
  EXPECT_NE(std::string(bad_base.status().message()).find("'base'"), std::string::npos);
}

TEST(ModelConfig, KeyGivenTwiceIsRejectedNamingBothLines) {
  Result<ModelConfig> twice = config_from_text("name=small\ngpt.heads=2\n\ngpt.heads=4\n");
  ASSERT_FALSE(twice.ok());
  const std::string message = twice.status().message();
  EXPECT_NE(message.find("gpt.heads"), std::string::npos) << message;
  EXPECT_NE(message.find("line 4"), std::string::npos) << message;
  EXPECT_NE(message.find("line 2"), std::string::npos) << message;
}

TEST(ModelConfig, OlderCheckpointKeysStillMeanWhatTheyTrainedWith) {
  // Before per-stage optimisers, optim.<field> was every stage's and optim.<stage>_steps the
  // step counts.
  Result<ModelConfig> old = config_from_text(
      "name=small\noptim.learning_rate=0.001\noptim.beta1=0.6\noptim.vq_steps=7\n"
      "optim.gpt_steps=9\n");
  ASSERT_TRUE(old.ok()) << old.status().message();
  for (TrainingStageKind kind :
       {TrainingStageKind::kVq, TrainingStageKind::kText, TrainingStageKind::kGpt}) {
    EXPECT_FLOAT_EQ(old.value().optim.stage(kind).learning_rate, 0.001f);
    EXPECT_FLOAT_EQ(old.value().optim.stage(kind).beta1, 0.6f);
  }
  EXPECT_EQ(old.value().optim.vq.steps, 7);
  EXPECT_EQ(old.value().optim.text.steps, small_config().optim.text.steps);
  EXPECT_EQ(old.value().optim.gpt.steps, 9);
  Result<ModelConfig> bad = config_from_text("optim.beta2=high\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(std::string(bad.status().message()).find("optim.beta2"), std::string::npos);
}

TEST(ModelConfig, TextChangesExactlyTheFieldsItNames) {
  ModelConfig c = small_config();
  c.hand.padding = ConvPadding::kCausal;
  c.hand.causal_right_pad = 1;
  c.gpt.pkeep = 0.37f;
  c.consistency.one_hot = ConsistencyOneHot::kGroundTruth;
  c.consistency.enabled = false;
  c.consistency.bidirectional = !c.consistency.bidirectional;
  c.optim.gpt.steps = 123;
  c.optim.text.beta2 = 0.95f;
  Result<ModelConfig> back = config_from_text(config_to_text(c));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value().consistency.bidirectional, c.consistency.bidirectional);
  EXPECT_EQ(back.value().optim.gpt.steps, 123);
  EXPECT_EQ(back.value().optim.vq.steps, small_config().optim.vq.steps);
  EXPECT_EQ(back.value().optim.text.beta2, 0.95f);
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
  c.optim.text.steps = 0;
  status = validate_config(c);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("optim.text.steps"), std::string::npos);
}

TEST(ModelConfig, OutOfRangeValueIsRejectedWithTheKeyNamed) {
  // Each line over `small` is refused by validate_config, naming its key.
  const char* const cases[] = {
      "optim.vq.learning_rate=-1e-4",
      "optim.gpt.learning_rate=0",
      "optim.text.beta1=1",
      "optim.gpt.beta2=-0.1",
      "optim.vq.weight_decay=-0.01",
      "optim.gpt.warmup_steps=-5",
      "optim.vq.lr_step_every=-1",
      "optim.gpt.lr_step_gamma=0",
      "optim.batch_size=0",
      "optim.window_frames=-64",
      "gpt.dropout=1",
      "gpt.pkeep=1.5",
      "gpt.block_size=1",
      "gpt.ff_multiplier=0",
      "gpt.base_layers=0",
      "gpt.eta_hand=-1",
      "body.ema_decay=1",
      "hand.commit_beta=-0.02",
      "face.down_t=-1",
      "text.context_length=0",
      "consistency.temperature=0",
      "consistency.lambda_hand_face=-1",
      "consistency.hidden_dim=0",
      "fps=0",
  };
  for (const char* line : cases) {
    const std::string text = std::string("name=small\n") + line + "\n";
    Result<ModelConfig> parsed = config_from_text(text);
    ASSERT_TRUE(parsed.ok()) << line << ": " << parsed.status().message();
    const Status status = validate_config(parsed.value());
    ASSERT_FALSE(status.is_ok()) << line;
    const std::string key = std::string(line).substr(0, std::string(line).find('='));
    EXPECT_NE(std::string(status.message()).find("'" + key), std::string::npos)
        << line << ": " << status.message();
  }
}

TEST(ModelMemory, BatchThatCannotFitIsRefusedNamingTheBatchSize) {
  constexpr std::uint64_t kGiB = 1024ull * 1024 * 1024;
  ModelConfig c = small_config();
  for (TrainingStageKind kind :
       {TrainingStageKind::kVq, TrainingStageKind::kText, TrainingStageKind::kGpt}) {
    EXPECT_TRUE(check_step_fits_memory(c, kind, 2 * kGiB).is_ok())
        << training_stage_kind_name(kind);
  }
  c.optim.batch_size = 1 << 20;
  const Status status = check_step_fits_memory(c, TrainingStageKind::kGpt, 16 * kGiB);
  ASSERT_EQ(status.code(), StatusCode::kOutOfMemory);
  const std::string message = status.message();
  EXPECT_NE(message.find("optim.batch_size"), std::string::npos) << message;
  EXPECT_NE(message.find("would fit"), std::string::npos) << message;
  // Unknown available memory: no check.
  EXPECT_TRUE(check_step_fits_memory(c, TrainingStageKind::kGpt, 0).is_ok());
}

TEST(ModelMemory, EstimateGrowsWithBatchAndBlockAndCountsAdamWState) {
  ModelConfig c = small_config();
  const StepMemoryEstimate base = estimate_step_memory(c, TrainingStageKind::kGpt);
  // Weights, gradients, two moments: 16 bytes per trainable parameter at least.
  EXPECT_GE(base.parameter_bytes,
            16 * stage_parameter_counts(c, TrainingStageKind::kGpt).trainable);
  c.optim.batch_size *= 2;
  const StepMemoryEstimate twice = estimate_step_memory(c, TrainingStageKind::kGpt);
  EXPECT_EQ(twice.parameter_bytes, base.parameter_bytes);
  EXPECT_GE(twice.activation_bytes, 2 * base.activation_bytes);
  c = small_config();
  c.gpt.block_size *= 2;
  // Longer windows: more of everything per position, attention quadratically (the text
  // encoder's share does not grow).
  EXPECT_GT(estimate_step_memory(c, TrainingStageKind::kGpt).activation_bytes,
            3 * base.activation_bytes / 2);
  // The paper's GPT at batch 256 needs tens of GiB (it was trained on an 80 GB GPU).
  const StepMemoryEstimate paper = estimate_step_memory(paper_config(), TrainingStageKind::kGpt);
  EXPECT_GT(paper.total(), 20ull << 30);
  EXPECT_LT(paper.total(), 200ull << 30);
}

}  // namespace
}  // namespace t2mx::models
