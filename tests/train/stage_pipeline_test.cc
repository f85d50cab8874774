// End-to-end tests of the whole pipeline in-process on a small synthetic packed dataset:
// `all` (vq body/hand/face, text, gpt) writes every checkpoint and lowers the GPT's validation
// loss; the GPT stage resumes to the same losses; its windows start at each motion's first
// token; the text stage aligns the text with every part the GPT generates; the text/gpt stages
// name a missing expert; a bad config or a batch that cannot fit is
// refused before anything trains, naming the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "tests/train/tiny_run_fixture.h"
#include "training/models/consistency.h"
#include "training/train/checkpoint.h"
#include "training/train/gpt_stage.h"
#include "training/train/stage_runs.h"
#include "training/train/text_stage.h"
#include "training/train/trainer.h"

namespace t2mx::train {
namespace {

StageRunOptions run_options(const std::string& out, std::int64_t steps) {
  return TinyRunTest::tiny_run_options(out, steps, 9);
}

// Reads the consistency extractors from a run's GPT checkpoint into `extractors`; fails where the
// checkpoint holds none.
bool load_consistency_extractors(const std::string& run,
                                 models::ConsistencyExtractors& extractors) {
  CheckpointParts parts;
  parts.torch_cpu_generator = false;
  parts.modules = {{"consistency", extractors.ptr().get()}};
  return load_checkpoint(checkpoint_path(run, "gpt"), parts, "gpt").ok();
}

class StagePipelineTest : public TinyRunTest {};

TEST_F(StagePipelineTest, AllRunsEveryStageAndTheGptResumesExactly) {
  const std::string out = run_dir("all");
  const Status status = run_all(run_options(out, 30));
  ASSERT_TRUE(status.is_ok()) << status.message();
  for (const char* stage : {"vq_body", "vq_hand", "vq_face", "text", "gpt"}) {
    Result<CheckpointMeta> meta = read_checkpoint_meta(checkpoint_path(out, stage));
    ASSERT_TRUE(meta.ok()) << stage << ": " << meta.status().message();
    EXPECT_EQ(meta->stage, stage);
    EXPECT_EQ(meta->step, 30);
  }
  const std::vector<double> gpt_val = TinyRunTest::logged_losses(log_path(out, "gpt"), "val");
  ASSERT_GE(gpt_val.size(), 2u);
  EXPECT_LT(gpt_val.back(), gpt_val.front()) << std::ifstream(log_path(out, "gpt")).rdbuf();
  const std::vector<double> text_val = TinyRunTest::logged_losses(log_path(out, "text"), "val");
  ASSERT_GE(text_val.size(), 2u);

  // The GPT stage alone, reusing the same experts (--experts-from): 6 steps straight vs 3 +
  // resume to 6.
  const std::string straight = run_dir("gpt_straight"), split = run_dir("gpt_split");
  auto reusing = [&](const std::string& folder, std::int64_t steps) {
    StageRunOptions options = run_options(folder, steps);
    options.experts_from = out;
    return options;
  };
  ASSERT_TRUE(run_gpt(reusing(straight, 6)).is_ok());
  for (const char* stage : {"vq_body", "vq_hand", "vq_face", "text"}) {
    std::ifstream a(checkpoint_path(out, stage), std::ios::binary);
    std::ifstream b(checkpoint_path(straight, stage), std::ios::binary);
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}),
              std::string(std::istreambuf_iterator<char>(b), {}))
        << stage << " is not the base run's";
  }
  ASSERT_TRUE(run_gpt(reusing(split, 3)).is_ok());
  StageRunOptions resume = reusing(split, 6);
  resume.resume = true;
  const Status resumed = run_gpt(resume);
  ASSERT_TRUE(resumed.is_ok()) << resumed.message();
  const std::vector<double> a = TinyRunTest::logged_losses(log_path(straight, "gpt"), "train");
  const std::vector<double> b = TinyRunTest::logged_losses(log_path(split, "gpt"), "train");
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::abs(a[i])) << i;

  // A run folder whose own expert differs is refused, naming the file.
  const std::string mixed = run_dir("gpt_mixed");
  std::filesystem::create_directories(mixed);
  std::ofstream(checkpoint_path(mixed, "vq_hand")) << "another expert";
  const Status refused = run_gpt(reusing(mixed, 1));
  ASSERT_FALSE(refused.is_ok());
  EXPECT_NE(std::string(refused.message()).find("vq_hand.ckpt differs"), std::string::npos)
      << refused.message();
}

// consistency.pretrain_steps with finetune = 0: the extractors are trained before the GPT and
// then never change ("pre-trained then frozen"); with finetune they keep learning.
TEST_F(StagePipelineTest, PretrainedFrozenConsistencyExtractorsDoNotChangeWhileTheGptTrains) {
  const std::string base = run_dir("cl_base");
  ASSERT_TRUE(run_all(run_options(base, 2)).is_ok());
  models::ModelConfig config = tiny_config();
  config.consistency.pretrain_steps = 5;
  config.consistency.finetune = false;
  const std::string frozen_config = run_dir("cl_frozen.txt");
  std::ofstream(frozen_config) << models::config_to_text(config);
  config.consistency.finetune = true;
  const std::string tuned_config = run_dir("cl_tuned.txt");
  std::ofstream(tuned_config) << models::config_to_text(config);
  auto extractors_after = [&](const std::string& config_path, const char* name,
                              std::int64_t steps) {
    StageRunOptions options = run_options(run_dir(name), steps);
    options.config = config_path;
    options.experts_from = base;
    const Status status = run_gpt(options);
    EXPECT_TRUE(status.is_ok()) << status.message();
    models::ConsistencyExtractors extractors(config.gpt.codebook_size, config.consistency);
    EXPECT_TRUE(load_consistency_extractors(run_dir(name), extractors));
    return torch::cat({extractors->body_extractor->output->weight.flatten(),
                       extractors->hand_extractor->output->weight.flatten()});
  };
  const torch::Tensor frozen_1 = extractors_after(frozen_config, "cl_frozen_1", 1);
  const torch::Tensor frozen_3 = extractors_after(frozen_config, "cl_frozen_3", 3);
  const torch::Tensor tuned_3 = extractors_after(tuned_config, "cl_tuned_3", 3);
  EXPECT_TRUE(torch::equal(frozen_1, frozen_3));  // GPT steps never touch them
  EXPECT_FALSE(torch::equal(frozen_3, tuned_3));  // fine-tuning does

  config.consistency.pretrain_steps = 0;
  config.consistency.finetune = false;
  EXPECT_FALSE(models::validate_config(config).is_ok());  // frozen random extractors: refused
}

// A body-only GPT has no pair of parts to be consistent about: with consistency enabled (and
// pre-training asked for, as `small` does) it trains as without, and its checkpoint holds no
// extractors.
TEST_F(StagePipelineTest, ABodyOnlyGptWithConsistencyEnabledTrainsWithoutExtractors) {
  const std::string base = run_dir("body_only_base");
  ASSERT_TRUE(run_all(run_options(base, 2)).is_ok());
  models::ModelConfig config = tiny_config();
  config.gpt.hand_branch = config.gpt.face_branch = false;
  config.consistency.enabled = true;
  config.consistency.pretrain_steps = 5;
  EXPECT_FALSE(models::consistency_applies(config));
  const std::string config_path = run_dir("body_only.txt");
  std::ofstream(config_path) << models::config_to_text(config);
  StageRunOptions options = run_options(run_dir("body_only"), 2);
  options.config = config_path;
  options.experts_from = base;
  const Status status = run_gpt(options);
  ASSERT_TRUE(status.is_ok()) << status.message();
  models::ConsistencyExtractors extractors(config.gpt.codebook_size, config.consistency);
  EXPECT_FALSE(load_consistency_extractors(run_dir("body_only"), extractors));
  config.gpt.hand_branch = true;  // one pair: body and hand
  EXPECT_TRUE(models::consistency_applies(config));
}

// Generation starts from the condition alone, so training must too: position 0 predicts a
// motion's first token, never a token from its middle; a motion longer than the block keeps
// its first block_size targets (no END), a shorter one ends in END, then PAD.
TEST_F(StagePipelineTest, GptWindowsStartAtEachMotionsFirstToken) {
  const std::string out = run_dir("windows");
  for (models::Modality m :
       {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
    ASSERT_TRUE(run_vq(run_options(out, 2), m).is_ok());
  }
  Result<data::PackedDataset> dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  GptStageOptions options;
  options.dataset = &dataset.value();
  options.config = tiny_config();
  options.run_dir = out;
  Result<std::unique_ptr<GptStage>> stage = GptStage::create(options);
  ASSERT_TRUE(stage.ok()) << stage.status().message();
  const int block = options.config.gpt.block_size;
  const std::int64_t end = options.config.gpt.codebook_size, pad = end + 1;
  // Synthetic motions are 60-300 frames = 15-75 tokens: some fit the tiny block, some do not.
  EXPECT_GT((*stage)->long_train_motions(), 0u);
  EXPECT_LT((*stage)->long_train_motions(), (*stage)->train_motions());
  const std::vector<std::size_t>& samples = (*stage)->validation_samples();
  ASSERT_GE(samples.size(), 2u);
  const models::GptTargets targets = (*stage)->batch_targets(samples);
  ASSERT_LE(targets.body.size(1), block);
  int long_ones = 0, short_ones = 0;
  for (std::size_t b = 0; b < samples.size(); ++b) {
    const std::vector<std::int64_t>& tokens = (*stage)->body_tokens(samples[b]);
    const torch::Tensor row = targets.body[static_cast<std::int64_t>(b)];
    for (std::int64_t i = 0; i < row.size(0); ++i) {
      const std::size_t at = static_cast<std::size_t>(i);
      const std::int64_t expected = at < tokens.size()    ? tokens[at]
                                    : at == tokens.size() ? end
                                                          : pad;
      ASSERT_EQ(row[i].item<std::int64_t>(), expected) << "sample " << samples[b] << " at " << i;
    }
    (tokens.size() >= static_cast<std::size_t>(block) ? long_ones : short_ones) += 1;
  }
  EXPECT_GT(long_ones + short_ones, 0);
}

TEST_F(StagePipelineTest, BadConfigOrBatchTooLargeForMemoryIsRefusedNamingTheKey) {
  const std::string folder = test_support::scratch_folder("bad_configs");
  const struct {
    const char* text;
    const char* key;
  } cases[] = {
      {"name=small\noptim.vq.learning_rate=-1e-4\n", "optim.vq.learning_rate"},
      {"name=small\ngpt.heads=3\n", "gpt.heads"},
      {"name=small\nbody.widht=64\n", "body.widht"},
      {"name=my_run\ngpt.heads=2\n", "base="},
      // A batch no machine has memory for (about 10^5 GiB for the small GPT).
      {"name=small\noptim.batch_size=400000000\n", "optim.batch_size"},
  };
  int index = 0;
  for (const auto& c : cases) {
    const std::string path = folder + "/config" + std::to_string(index++) + ".txt";
    std::ofstream(path) << c.text;
    StageRunOptions options = run_options(run_dir("refused"), 2);
    options.config = path;
    for (const Status& status : {run_vq(options, models::Modality::kBody), run_all(options)}) {
      ASSERT_FALSE(status.is_ok()) << c.text;
      const std::string message = status.message();
      EXPECT_NE(message.find(c.key), std::string::npos) << message;
      EXPECT_EQ(message.find("frame #"), std::string::npos) << message;  // no C++ stack
    }
  }
  EXPECT_FALSE(std::filesystem::exists(checkpoint_path(run_dir("refused"), "vq_body")));
}

// Aligned with the body alone, a frozen text encoder need not keep the gesture and expression
// words (docs/quality.md): the text stage's motion feature sums a projection per part, so the
// face's and the hand's projections enter its loss; text.align_all_parts=0 keeps the body alone.
TEST_F(StagePipelineTest, TheTextStageAlignsTheTextWithEveryPartTheGptGenerates) {
  const std::string experts = run_dir("text_alignment");
  for (models::Modality modality :
       {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
    const Status trained = run_vq(run_options(experts, 2), modality);
    ASSERT_TRUE(trained.is_ok()) << trained.message();
  }
  Result<data::PackedDataset> dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok()) << dataset.status().message();
  auto projections_of = [](TextStage& stage) {
    CheckpointParts parts;
    stage.add_checkpoint_parts(&parts);
    std::map<std::string, torch::nn::Module*> projections;
    for (const auto& [name, module] : parts.modules) {
      if (name.rfind("text_motion_projection", 0) == 0) projections[name] = module;
    }
    return projections;
  };
  // The first training batch's loss (the tiny dataset's few validation samples have no face);
  // every stage made here draws the same batch and starts from the same weights.
  auto first_batch_loss = [](TextStage& stage) {
    torch::NoGradGuard no_grad;
    return stage.train_losses().front().second.item<double>();
  };
  TextStageOptions options;
  options.dataset = &dataset.value();
  options.config = tiny_config();
  options.run_dir = experts;
  auto make_stage = [&options]() {
    torch::manual_seed(5);
    return TextStage::create(options);
  };
  Result<std::unique_ptr<TextStage>> aligned = make_stage();
  ASSERT_TRUE(aligned.ok()) << aligned.status().message();
  ASSERT_EQ(projections_of(**aligned).size(), 3u);
  const double whole = first_batch_loss(**aligned);
  Result<std::unique_ptr<TextStage>> again = make_stage();
  ASSERT_TRUE(again.ok()) << again.status().message();
  ASSERT_EQ(first_batch_loss(**again), whole) << "two stages made alike differ";
  for (const char* part : {"text_motion_projection_face", "text_motion_projection_hand"}) {
    Result<std::unique_ptr<TextStage>> stage = make_stage();
    ASSERT_TRUE(stage.ok()) << stage.status().message();
    std::map<std::string, torch::nn::Module*> projections = projections_of(**stage);
    ASSERT_EQ(projections.count(part), 1u) << part;
    {
      torch::NoGradGuard no_grad;
      for (torch::Tensor& p : projections[part]->parameters()) p.zero_();
    }
    const double without = first_batch_loss(**stage);
    EXPECT_GT(std::abs(without - whole), 1e-6) << part << " does not enter the loss";
  }

  options.config.text.align_all_parts = false;
  Result<std::unique_ptr<TextStage>> body_alone = TextStage::create(options);
  ASSERT_TRUE(body_alone.ok()) << body_alone.status().message();
  const std::map<std::string, torch::nn::Module*> projections = projections_of(**body_alone);
  ASSERT_EQ(projections.size(), 1u);
  EXPECT_EQ(projections.begin()->first, "text_motion_projection");
  EXPECT_EQ(text_aligned_modalities(options.config),
            std::vector<models::Modality>{models::Modality::kBody});
  // A checkpoint's config from before the key existed means the body alone.
  std::string before = models::config_to_text(tiny_config());
  const std::size_t key = before.find("text.align_all_parts=");
  ASSERT_NE(key, std::string::npos) << before;
  before.erase(key, before.find('\n', key) + 1 - key);
  const Result<models::ModelConfig> old = models::config_from_text(before);
  ASSERT_TRUE(old.ok()) << old.status().message();
  EXPECT_FALSE(old->text.align_all_parts);
}

TEST_F(StagePipelineTest, LaterStagesNameTheMissingExpert) {
  const std::string out = run_dir("empty_run");
  Status status = run_gpt(run_options(out, 2));
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("vq_body.ckpt"), std::string::npos);
  status = run_text(run_options(out, 2));
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("vq --modality body"), std::string::npos);
}

// A stage a signal stopped (its checkpoint written) is not a success: `all` and scripts stop
// there, and the message says how to go on.
TEST(StageOutcome, AStageStoppedByASignalFailsNamingItsCheckpointAndResume) {
  StageRunOptions run;
  run.out = "runs/r1";
  TrainingOutcome outcome;
  outcome.final_step = 7;
  outcome.interrupted = true;
  const Status stopped = stage_outcome(outcome, "vq_body", run);
  ASSERT_FALSE(stopped.is_ok());
  EXPECT_EQ(stopped.code(), StatusCode::kFailedPrecondition);
  const std::string message = stopped.message();
  EXPECT_NE(message.find("step 7"), std::string::npos) << message;
  EXPECT_NE(message.find("runs/r1/vq_body.ckpt"), std::string::npos) << message;
  EXPECT_NE(message.find("--resume"), std::string::npos) << message;
  outcome.interrupted = false;
  testing::internal::CaptureStderr();
  EXPECT_TRUE(stage_outcome(outcome, "vq_body", run).is_ok());
  EXPECT_NE(testing::internal::GetCapturedStderr().find("vq_body: step 7"), std::string::npos);
  const Result<TrainingOutcome> failed = Status::error(StatusCode::kIoError, "disk full");
  EXPECT_EQ(stage_outcome(failed, "gpt", run).code(), StatusCode::kIoError);
}

}  // namespace
}  // namespace t2mx::train
