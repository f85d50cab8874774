// Tests of training checkpoints (training/train/checkpoint.h): exact round trip of every tensor
// (parameters and buffers), AdamW state and generator states; atomic replacement; verification.
#include "training/train/checkpoint.h"
#include "tests/support/scratch_files.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <filesystem>

namespace t2mx::train {
namespace {

// A module with parameters, a nested module and buffers (as the EMA quantizer keeps its state).
struct EmaLikeImpl : torch::nn::Module {
  EmaLikeImpl() {
    proj = register_module("proj", torch::nn::Linear(5, 3));
    codebook = register_buffer("codebook", torch::randn({4, 3}));
    code_count = register_buffer("code_count", torch::rand({4}));
  }
  torch::Tensor forward(const torch::Tensor& x) {
    return (proj->forward(x).unsqueeze(1) - codebook).pow(2).sum() * code_count.sum();
  }
  torch::nn::Linear proj{nullptr};
  torch::Tensor codebook, code_count;
};
TORCH_MODULE(EmaLike);

std::string temp_folder(const char* name) {
  return test_support::scratch_folder(name);
}

void adam_steps(EmaLike& module, torch::optim::AdamW& optimizer, int steps) {
  for (int i = 0; i < steps; ++i) {
    optimizer.zero_grad();
    module->forward(torch::ones({2, 5}) * (i + 1)).backward();
    optimizer.step();
  }
}

void expect_same_tensors(torch::nn::Module& a, torch::nn::Module& b) {
  const auto pa = a.named_parameters(), pb = b.named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  const auto ba = a.named_buffers(), bb = b.named_buffers();
  ASSERT_EQ(ba.size(), bb.size());
  for (const auto& item : ba) EXPECT_TRUE(torch::equal(item.value(), bb[item.key()])) << item.key();
}

TEST(Checkpoint, RoundTripRestoresTensorsOptimizerAndGenerators) {
  const std::string folder = temp_folder("roundtrip");
  torch::manual_seed(1);
  EmaLike saved;
  torch::optim::AdamW saved_optimizer(saved->parameters(), torch::optim::AdamWOptions(1e-2));
  adam_steps(saved, saved_optimizer, 3);
  saved->codebook.mul_(0.5);  // buffers change outside the optimizer, like the EMA update
  std::mt19937_64 sampler_rng(77);
  sampler_rng.discard(13);

  CheckpointMeta meta;
  meta.stage = "vq_body";
  meta.step = 3;
  meta.seed = 0xfedcba9876543210ull;  // above INT64_MAX: stored bit for bit
  meta.config_text = "vq_body.width=8\n";
  meta.notes["sampler"] = "0 12 2";
  CheckpointParts parts{{{"vq_body", saved.ptr().get()}},
                        {{"main", &saved_optimizer}},
                        {{"sampler", &sampler_rng}},
                        true};
  const std::string path = folder + "/vq_body.ckpt";
  ASSERT_TRUE(save_checkpoint(path, meta, parts).is_ok());
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // What continuing from here would draw.
  const torch::Tensor torch_next = torch::rand({6});
  const std::uint64_t sampler_next = sampler_rng();

  torch::manual_seed(999);  // a different initialisation and generator position
  EmaLike loaded;
  torch::optim::AdamW loaded_optimizer(loaded->parameters(), torch::optim::AdamWOptions(1e-2));
  std::mt19937_64 loaded_rng(5);
  Result<CheckpointMeta> read = load_checkpoint(path,
                                                CheckpointParts{{{"vq_body", loaded.ptr().get()}},
                                                                {{"main", &loaded_optimizer}},
                                                                {{"sampler", &loaded_rng}},
                                                                true},
                                                "vq_body");
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->stage, "vq_body");
  EXPECT_EQ(read->step, 3);
  EXPECT_EQ(read->seed, meta.seed);
  EXPECT_EQ(read->config_text, meta.config_text);
  EXPECT_EQ(read->notes, meta.notes);
  expect_same_tensors(*saved, *loaded);
  EXPECT_TRUE(torch::equal(torch::rand({6}), torch_next));
  EXPECT_EQ(loaded_rng(), sampler_next);

  // Optimizer state: two more identical steps give identical parameters (Adam moments restored).
  adam_steps(saved, saved_optimizer, 2);
  adam_steps(loaded, loaded_optimizer, 2);
  expect_same_tensors(*saved, *loaded);

  Result<CheckpointMeta> only_meta = read_checkpoint_meta(path);
  ASSERT_TRUE(only_meta.ok());
  EXPECT_EQ(only_meta->step, 3);
  std::filesystem::remove_all(folder);
}

TEST(Checkpoint, FailedSaveLeavesTheOldCheckpointIntact) {
  const std::string folder = temp_folder("atomic");
  torch::manual_seed(2);
  EmaLike module;
  const torch::Tensor original_weight = module->proj->weight.clone();
  const std::string path = folder + "/gpt.ckpt";
  CheckpointMeta meta;
  meta.stage = "gpt";
  meta.step = 10;
  CheckpointParts parts{{{"gpt", module.ptr().get()}}, {}, {}, false};
  ASSERT_TRUE(save_checkpoint(path, meta, parts).is_ok());

  // The temp file cannot be created (a folder is in its place): the save must fail cleanly.
  std::filesystem::create_directories(path + ".tmp");
  {
    torch::NoGradGuard no_grad;
    module->proj->weight.add_(1.0);
  }
  meta.step = 20;
  const Status failed = save_checkpoint(path, meta, parts);
  EXPECT_EQ(failed.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(failed.message()).find("gpt.ckpt.tmp"), std::string::npos);

  EmaLike reloaded;
  Result<CheckpointMeta> read =
      load_checkpoint(path, CheckpointParts{{{"gpt", reloaded.ptr().get()}}, {}, {}, false});
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_EQ(read->step, 10);
  EXPECT_TRUE(torch::equal(reloaded->proj->weight, original_weight));
  std::filesystem::remove_all(folder);
}

TEST(Checkpoint, MismatchesAreRejectedNamingTheEntry) {
  const std::string folder = temp_folder("verify");
  EmaLike module;
  const std::string path = folder + "/text.ckpt";
  CheckpointMeta meta;
  meta.stage = "text";
  ASSERT_TRUE(
      save_checkpoint(path, meta, CheckpointParts{{{"text", module.ptr().get()}}, {}, {}, true})
          .is_ok());

  Result<CheckpointMeta> wrong_stage =
      load_checkpoint(path, CheckpointParts{{}, {}, {}, false}, "gpt");
  ASSERT_FALSE(wrong_stage.ok());
  EXPECT_NE(std::string(wrong_stage.status().message()).find("'text', not 'gpt'"),
            std::string::npos);

  Result<CheckpointMeta> missing =
      load_checkpoint(path, CheckpointParts{{{"gpt", module.ptr().get()}}, {}, {}, false});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(std::string(missing.status().message()).find("module_gpt"), std::string::npos);

  std::mt19937_64 rng;
  Result<CheckpointMeta> no_rng =
      load_checkpoint(path, CheckpointParts{{}, {}, {{"sampler", &rng}}, false});
  ASSERT_FALSE(no_rng.ok());
  EXPECT_NE(std::string(no_rng.status().message()).find("rng_sampler"), std::string::npos);

  // Same names, other shape: the codebook buffer is (4, 3) in the file.
  struct WiderImpl : torch::nn::Module {
    WiderImpl() {
      proj = register_module("proj", torch::nn::Linear(5, 3));
      codebook = register_buffer("codebook", torch::zeros({8, 3}));
      code_count = register_buffer("code_count", torch::zeros({4}));
    }
    torch::nn::Linear proj{nullptr};
    torch::Tensor codebook, code_count;
  };
  auto wider = std::make_shared<WiderImpl>();
  Result<CheckpointMeta> shape =
      load_checkpoint(path, CheckpointParts{{{"text", wider.get()}}, {}, {}, false});
  ASSERT_FALSE(shape.ok());
  EXPECT_NE(std::string(shape.status().message()).find("codebook"), std::string::npos);

  Result<CheckpointMeta> absent = read_checkpoint_meta(folder + "/none.ckpt");
  EXPECT_EQ(absent.status().code(), StatusCode::kNotFound);
  {
    std::FILE* junk = std::fopen((folder + "/junk.ckpt").c_str(), "wb");
    std::fputs("not a zip archive", junk);
    std::fclose(junk);
  }
  EXPECT_EQ(read_checkpoint_meta(folder + "/junk.ckpt").status().code(), StatusCode::kInvalidFile);
  EXPECT_EQ(save_checkpoint(folder + "/x.ckpt", meta,
                            CheckpointParts{{{"bad.name", module.ptr().get()}}, {}, {}, false})
                .code(),
            StatusCode::kInvalidArgument);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace t2mx::train
