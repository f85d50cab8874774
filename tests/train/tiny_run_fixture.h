// Fixtures for the stage tests: a small synthetic packed dataset (training/data/synth, every
// subset: body, face-only, body+hand, whole-body lower quality) and a tiny model config written
// as a key=value file, both in a fresh temp folder per test binary.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/scratch_files.h"
#include "training/data/synth/synth_dataset_writer.h"
#include "training/models/model_config.h"
#include "training/train/stage_runs.h"

namespace t2mx::train {

inline models::ModelConfig tiny_config() {
  models::ModelConfig c = models::small_config();
  c.name = "tiny";
  for (models::VqConfig* v : {&c.body, &c.hand, &c.face}) {
    v->width = 16;
    v->code_dim = 16;
    v->codebook_size = 32;
    v->depth = 1;
    v->down_t = 2;
  }
  c.text.width = 16;
  c.text.layers = 1;
  c.text.heads = 2;
  c.text.output_dim = 16;
  c.text.trainable = true;
  c.gpt.codebook_size = 32;
  c.gpt.code_dim = 16;
  c.gpt.condition_dim = 16;
  c.gpt.embed_dim = 16;
  c.gpt.heads = 2;
  c.gpt.base_layers = 1;
  c.gpt.branch_layers = 1;
  c.gpt.block_size = 33;
  c.consistency.hidden_dim = 8;
  c.consistency.feature_dim = 8;
  c.consistency.pretrain_steps = 0;  // tests that pre-train set it (1000 steps is small's)
  c.optim.batch_size = 6;
  for (models::StageOptimConfig* s : {&c.optim.vq, &c.optim.text, &c.optim.gpt}) {
    s->learning_rate = 2e-3f;
    s->warmup_steps = 2;
    s->lr_step_every = 0;
  }
  c.optim.window_frames = 32;
  return c;
}

class TinyRunTest : public testing::Test {
 public:
  static void SetUpTestSuite() {
    folder_ = new std::string(test_support::scratch_folder("tiny_run"));
    synth::SynthOptions options;
    options.seed = 11;
    synth::SynthWriteOptions write;
    write.path = data_path();
    write.count = 48;
    write.threads = 1;
    const Status status = synth::write_synth_dataset(options, write);
    ASSERT_TRUE(status.is_ok()) << status.message();
    std::ofstream(config_path()) << models::config_to_text(tiny_config());
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*folder_);
    delete folder_;
  }
  static std::string data_path() { return *folder_ + "/synth.t2mxdata"; }
  static std::string config_path() { return *folder_ + "/tiny_config.txt"; }
  static std::string run_dir(const char* name) { return *folder_ + "/" + name; }

  // A quiet, single-threaded run of the tiny config on the tiny dataset into `out`.
  static StageRunOptions tiny_run_options(const std::string& out, std::int64_t steps,
                                          std::uint64_t seed) {
    StageRunOptions options;
    options.data = data_path();
    options.config = config_path();
    options.out = out;
    options.seed = seed;
    options.steps = steps;
    options.threads = 1;
    options.progress = TrainingProgress::Mode::kQuiet;
    return options;
  }

  // Total losses of one phase ("train" or "val") from a run's CSV log, in step order.
  static std::vector<double> logged_losses(const std::string& log, const std::string& phase) {
    std::ifstream in(log);
    std::string line;
    std::getline(in, line);  // header
    std::vector<double> losses;
    while (std::getline(in, line)) {
      std::stringstream fields(line);
      std::string step, row_phase, loss;
      std::getline(fields, step, ',');
      std::getline(fields, row_phase, ',');
      std::getline(fields, loss, ',');
      if (row_phase == phase) losses.push_back(std::stod(loss));
    }
    return losses;
  }

  static std::string* folder_;
};

inline std::string* TinyRunTest::folder_ = nullptr;

// A suite that shares one tiny run, trained once per test process (`Steps` steps of every
// stage, seed `Seed`) into run_dir("run"): run_path() names it.
template <std::int64_t Steps, std::uint64_t Seed>
class TrainedTinyRunTest : public TinyRunTest {
 public:
  static void SetUpTestSuite() {
    TinyRunTest::SetUpTestSuite();
    run_ = new std::string(run_dir("run"));
    const Status trained = run_all(tiny_run_options(*run_, Steps, Seed));
    ASSERT_TRUE(trained.is_ok()) << trained.message();
  }
  static void TearDownTestSuite() {
    delete run_;
    run_ = nullptr;
    TinyRunTest::TearDownTestSuite();
  }
  static const std::string& run_path() { return *run_; }

 private:
  static inline std::string* run_ = nullptr;
};

}  // namespace t2mx::train
