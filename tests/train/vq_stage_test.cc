// End-to-end tests of `t2mx-train vq` in-process (training/train/stage_runs.h, vq_stage.h) on a
// small synthetic packed dataset: the loss falls, the run's files hold what they should, the
// face expert trains on face-only samples, and --device cuda is a clear error here.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "tests/train/tiny_run_fixture.h"
#include "training/train/checkpoint.h"
#include "training/train/stage_runs.h"
#include "training/train/trainer.h"

namespace t2mx::train {
namespace {

StageRunOptions run_options(const std::string& out, std::int64_t steps) {
  return TinyRunTest::tiny_run_options(out, steps, 5);
}

double mean_of(const std::vector<double>& values, std::size_t begin, std::size_t end) {
  double sum = 0;
  for (std::size_t i = begin; i < end; ++i) sum += values[i];
  return sum / static_cast<double>(end - begin);
}

class VqStageTest : public TinyRunTest {};

TEST_F(VqStageTest, BodyExpertTrainingLowersItsLoss) {
  const std::string out = run_dir("vq_body");
  const Status status = run_vq(run_options(out, 60), models::Modality::kBody);
  ASSERT_TRUE(status.is_ok()) << status.message();
  const std::vector<double> train = TinyRunTest::logged_losses(log_path(out, "vq_body"), "train");
  ASSERT_EQ(train.size(), 60u);
  const std::vector<double> val = TinyRunTest::logged_losses(log_path(out, "vq_body"), "val");
  ASSERT_EQ(val.size(), 11u);  // untrained baseline, then every 6 steps
  EXPECT_LT(val.back(), 0.92 * val.front()) << std::ifstream(log_path(out, "vq_body")).rdbuf();
  EXPECT_LT(mean_of(train, 40, 60), mean_of(train, 0, 20));

  Result<CheckpointMeta> meta = read_checkpoint_meta(checkpoint_path(out, "vq_body"));
  ASSERT_TRUE(meta.ok()) << meta.status().message();
  EXPECT_EQ(meta->stage, "vq_body");
  EXPECT_EQ(meta->step, 60);
  EXPECT_EQ(meta->seed, 5u);
  EXPECT_EQ(meta->config_text, models::config_to_text(tiny_config()));
  EXPECT_TRUE(std::filesystem::exists(loss_curve_path(out, "vq_body")));
}

TEST_F(VqStageTest, FaceExpertTrainsAndResumesToTheSameLosses) {
  const std::string straight = run_dir("vq_face_straight");
  ASSERT_TRUE(run_vq(run_options(straight, 8), models::Modality::kFace).is_ok());
  const std::string split = run_dir("vq_face_split");
  ASSERT_TRUE(run_vq(run_options(split, 4), models::Modality::kFace).is_ok());
  StageRunOptions resume = run_options(split, 8);
  resume.resume = true;
  const Status resumed = run_vq(resume, models::Modality::kFace);
  ASSERT_TRUE(resumed.is_ok()) << resumed.message();
  const std::vector<double> a = TinyRunTest::logged_losses(log_path(straight, "vq_face"), "train");
  const std::vector<double> b = TinyRunTest::logged_losses(log_path(split, "vq_face"), "train");
  ASSERT_EQ(a.size(), 8u);
  ASSERT_EQ(b.size(), 8u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * std::abs(a[i])) << i;
}

TEST_F(VqStageTest, CudaOnACpuOnlyLibTorchIsAClearError) {
  StageRunOptions options = run_options(run_dir("cuda"), 2);
  options.device = "cuda";
  const Status status = run_vq(options, models::Modality::kBody);
  if (torch::cuda::is_available()) GTEST_SKIP() << "this LibTorch has CUDA";
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("torch::cuda::is_available()"), std::string::npos);
}

TEST_F(VqStageTest, BadConfigAndDataAreNamed) {
  StageRunOptions options = run_options(run_dir("bad"), 2);
  options.config = "no-such-config";
  Status status = run_vq(options, models::Modality::kBody);
  EXPECT_NE(std::string(status.message()).find("--config"), std::string::npos);
  options = run_options(run_dir("bad"), 2);
  options.data = run_dir("missing.t2mxdata");
  status = run_vq(options, models::Modality::kBody);
  EXPECT_NE(std::string(status.message()).find("--data"), std::string::npos);
}

}  // namespace
}  // namespace t2mx::train
