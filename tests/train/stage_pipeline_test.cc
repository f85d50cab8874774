// End-to-end tests of the whole pipeline in-process on a small synthetic packed dataset:
// `all` (vq body/hand/face, text, gpt) writes every checkpoint and lowers the GPT's validation
// loss; the GPT stage resumes to the same losses; the text/gpt stages name a missing expert.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/train/tiny_run_fixture.h"
#include "training/train/checkpoint.h"
#include "training/train/stage_runs.h"
#include "training/train/trainer.h"

namespace t2mx::train {
namespace {

StageRunOptions run_options(const std::string& out, std::int64_t steps) {
  return TinyRunTest::tiny_run_options(out, steps, 9);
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

  // The GPT stage alone, from the same experts: 6 steps straight vs 3 + resume to 6.
  const std::string straight = run_dir("gpt_straight"), split = run_dir("gpt_split");
  for (const std::string& folder : {straight, split}) {
    std::filesystem::create_directories(folder);
    for (const char* stage : {"vq_body", "vq_hand", "vq_face", "text"}) {
      std::filesystem::copy_file(checkpoint_path(out, stage), checkpoint_path(folder, stage));
    }
  }
  ASSERT_TRUE(run_gpt(run_options(straight, 6)).is_ok());
  ASSERT_TRUE(run_gpt(run_options(split, 3)).is_ok());
  StageRunOptions resume = run_options(split, 6);
  resume.resume = true;
  const Status resumed = run_gpt(resume);
  ASSERT_TRUE(resumed.is_ok()) << resumed.message();
  const std::vector<double> a = TinyRunTest::logged_losses(log_path(straight, "gpt"), "train");
  const std::vector<double> b = TinyRunTest::logged_losses(log_path(split, "gpt"), "train");
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::abs(a[i])) << i;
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

}  // namespace
}  // namespace t2mx::train
