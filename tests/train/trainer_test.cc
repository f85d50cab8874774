// Tests of the training loop (training/train/trainer.h) on a small real stage
// (regression_stage.h): exact resumption, the learning-rate schedule, the CSV log and image.
#include "training/train/trainer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "tests/support/scratch_files.h"
#include "tests/train/regression_stage.h"

namespace t2mx::train {
namespace {

std::string temp_folder(const char* name) {
  const std::string folder = test_support::scratch_path(name);  // made by the trainer
  std::filesystem::remove_all(folder);
  return folder;
}

TrainerOptions options_for(const std::string& out, std::int64_t steps) {
  TrainerOptions options;
  options.out_dir = out;
  options.steps = steps;
  options.seed = 3;
  options.config_text = "regression\n";
  options.learning_rate = 1e-2f;
  options.warmup_steps = 5;
  options.lr_step_every = 15;
  options.lr_step_gamma = 0.5f;
  options.grad_clip_norm = 1.0;
  options.validate_every = 4;
  options.checkpoint_every = 6;
  options.progress = TrainingProgress::Mode::kQuiet;
  return options;
}

std::vector<LogRow> rows_after(const TrainingOutcome& outcome, std::int64_t step) {
  std::vector<LogRow> rows;
  for (const LogRow& row : outcome.rows) {
    if (row.step > step) rows.push_back(row);
  }
  return rows;
}

TEST(Trainer, ResumedRunGivesTheLossesOfAnUninterruptedRun) {
  torch::set_num_threads(1);
  const std::int64_t n = 10;
  const std::string straight = temp_folder("straight");
  const std::string split = temp_folder("split");

  torch::manual_seed(3);
  RegressionStage whole(3);
  Result<TrainingOutcome> full = run_training(whole, options_for(straight, 2 * n));
  ASSERT_TRUE(full.ok()) << full.status().message();
  EXPECT_EQ(full->final_step, 2 * n);

  torch::manual_seed(3);
  RegressionStage first_half(3);
  Result<TrainingOutcome> part = run_training(first_half, options_for(split, n));
  ASSERT_TRUE(part.ok()) << part.status().message();
  // Move every generator on, as a new process would start from elsewhere.
  torch::manual_seed(12345);
  torch::rand({100});
  RegressionStage second_half(3);
  TrainerOptions resume = options_for(split, 2 * n);
  resume.resume = true;
  Result<TrainingOutcome> rest = run_training(second_half, resume);
  ASSERT_TRUE(rest.ok()) << rest.status().message();
  EXPECT_EQ(rest->first_step, n);
  EXPECT_EQ(rest->final_step, 2 * n);

  const std::vector<LogRow> expected = rows_after(*full, n);
  const std::vector<LogRow> resumed = rows_after(*rest, n);
  ASSERT_EQ(expected.size(), resumed.size());
  ASSERT_GE(expected.size(), static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(expected[i].step, resumed[i].step);
    ASSERT_EQ(expected[i].phase, resumed[i].phase);
    for (std::size_t k = 0; k < expected[i].values.size(); ++k) {
      const double a = expected[i].values[k], b = resumed[i].values[k];
      EXPECT_LE(std::abs(a - b), 1e-6 * std::abs(a))
          << "step " << expected[i].step << " term " << k;
    }
    EXPECT_EQ(expected[i].lr, resumed[i].lr);
  }
  // Same final weights too.
  for (const auto& item : whole.net()->named_parameters()) {
    EXPECT_TRUE(
        torch::allclose(item.value(), second_half.net()->named_parameters()[item.key()], 1e-6, 0))
        << item.key();
  }
  // The resumed log holds the first half's rows (read back) and the second half's, once each.
  std::ifstream log(log_path(split, "regression"));
  std::string line;
  std::getline(log, line);
  EXPECT_EQ(line, "step,phase,loss,abs_error,lr,seconds");
  int train_rows = 0;
  while (std::getline(log, line)) train_rows += line.find(",train,") != std::string::npos;
  EXPECT_EQ(train_rows, 2 * n);
  std::filesystem::remove_all(straight);
  std::filesystem::remove_all(split);
}

TEST(Trainer, ResumeFromAMidRunCheckpointDropsLaterLogRows) {
  torch::set_num_threads(1);
  const std::string out = temp_folder("midrun");
  torch::manual_seed(3);
  RegressionStage stage(3);
  TrainerOptions options = options_for(out, 9);  // checkpoints at 6 and 9
  ASSERT_TRUE(run_training(stage, options).ok());
  // Simulate a crash after step 9's row but with the checkpoint of step 6: rewrite it at 6.
  torch::manual_seed(3);
  RegressionStage again(3);
  const std::string other = temp_folder("midrun_ref");
  ASSERT_TRUE(run_training(again, options_for(other, 6)).ok());
  std::filesystem::copy_file(checkpoint_path(other, "regression"),
                             checkpoint_path(out, "regression"),
                             std::filesystem::copy_options::overwrite_existing);
  RegressionStage resumed_stage(3);
  options.resume = true;
  options.steps = 9;
  Result<TrainingOutcome> resumed = run_training(resumed_stage, options);
  ASSERT_TRUE(resumed.ok()) << resumed.status().message();
  EXPECT_EQ(resumed->first_step, 6);
  int rows_at_9 = 0;
  for (const LogRow& row : resumed->rows) rows_at_9 += row.step == 9 && row.phase == "train";
  EXPECT_EQ(rows_at_9, 1);
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(other);
}

TEST(Trainer, LossFallsAndTheRunFilesAreWritten) {
  torch::set_num_threads(1);
  const std::string out = temp_folder("files");
  torch::manual_seed(4);
  RegressionStage stage(4);
  TrainerOptions options = options_for(out, 60);
  options.lr_step_every = 0;
  options.learning_rate = 3e-2f;
  Result<TrainingOutcome> outcome = run_training(stage, options);
  ASSERT_TRUE(outcome.ok()) << outcome.status().message();
  std::vector<double> val;
  for (const LogRow& row : outcome->rows) {
    if (row.phase == "val") val.push_back(row.values[0]);
  }
  ASSERT_EQ(val.size(), 16u);  // the untrained baseline at step 0, then every 4 steps to 60
  EXPECT_LT(val.back(), 0.2 * val.front());
  EXPECT_TRUE(std::filesystem::exists(checkpoint_path(out, "regression")));
  EXPECT_TRUE(std::filesystem::exists(loss_curve_path(out, "regression")));
  EXPECT_TRUE(std::filesystem::exists(out + "/regression_config.txt"));
  Result<CheckpointMeta> meta = read_checkpoint_meta(checkpoint_path(out, "regression"));
  ASSERT_TRUE(meta.ok());
  EXPECT_EQ(meta->step, 60);
  EXPECT_EQ(meta->config_text, "regression\n");
  EXPECT_EQ(meta->notes.count("sampler"), 1u);

  // A second run into the same folder without --resume must not overwrite it.
  RegressionStage other(4);
  Result<TrainingOutcome> refused = run_training(other, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(std::string(refused.status().message()).find("--resume"), std::string::npos);
  // Resuming with another seed is refused too (the run would not be reproducible).
  options.resume = true;
  options.seed = 5;
  EXPECT_FALSE(run_training(other, options).ok());
  std::filesystem::remove_all(out);
}

TEST(Trainer, LearningRateWarmsUpThenSteps) {
  TrainerOptions options;
  options.learning_rate = 1.0f;
  options.warmup_steps = 4;
  options.lr_step_every = 10;
  options.lr_step_gamma = 0.5f;
  EXPECT_DOUBLE_EQ(learning_rate_at(options, 0), 0.25);
  EXPECT_DOUBLE_EQ(learning_rate_at(options, 3), 1.0);
  EXPECT_DOUBLE_EQ(learning_rate_at(options, 9), 1.0);
  EXPECT_DOUBLE_EQ(learning_rate_at(options, 10), 0.5);
  EXPECT_DOUBLE_EQ(learning_rate_at(options, 25), 0.25);
  options.steps = 0;
  RegressionStage stage(1);
  EXPECT_EQ(run_training(stage, options).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::train
