// Data-parallel training as a user runs it: t2mx-train processes on this machine, one per rank,
// meeting through a FileStore in the test's own folder (so parallel test processes never share
// a store, port or run folder). Weights and gradients are read back from the checkpoints.
#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"
#include "training/models/vq_vae.h"
#include "training/train/checkpoint.h"
#include "training/train/gpt_stage.h"
#include "training/train/vq_stage.h"

extern char** environ;

namespace t2mx::train {
namespace {

// A started t2mx-train; its stdout and stderr go to `log`.
struct Child {
  pid_t pid = -1;
  std::string log;
};

// `environment` entries ("NAME=value") are added to this process's environment.
Child start(const std::vector<std::string>& args, const std::string& log,
            std::vector<std::string> environment = {}) {
  std::vector<std::string> argv_text = {T2MX_TRAIN_EXE};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& arg : argv_text) argv.push_back(arg.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  Child child;
  child.log = log;
  std::vector<char*> envp;
  for (char** variable = environ; *variable != nullptr; ++variable) envp.push_back(*variable);
  for (std::string& variable : environment) envp.push_back(variable.data());
  envp.push_back(nullptr);
  const int error = posix_spawn(&child.pid, argv[0], &files, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&files);
  EXPECT_EQ(error, 0) << "cannot start " << argv[0];
  return child;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The exit status, or -1 after killing a child that outlived `seconds` (a hang).
int finish(const Child& child, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (waitpid(child.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child.pid, SIGKILL);
      waitpid(child.pid, &status, 0);
      ADD_FAILURE() << "t2mx-train still ran after " << seconds << " s:\n" << read_text(child.log);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Whether `path` exists within `seconds` (a rank's first checkpoint: training is under way).
bool appears(const std::string& path, double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!std::filesystem::exists(path) && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::filesystem::exists(path);
}

class DataParallelTest : public TinyRunTest {
 protected:
  // SGD with a learning rate that moves the weights well beyond the 1e-5 the runs must agree to.
  static std::string sgd_config(int batch_size = 6) {
    models::ModelConfig config = tiny_config();
    for (models::StageOptimConfig* stage :
         {&config.optim.vq, &config.optim.text, &config.optim.gpt}) {
      stage->learning_rate = 0.05f;
      stage->warmup_steps = 0;
    }
    config.optim.batch_size = batch_size;
    const std::string path =
        test_support::scratch_path("sgd_config_" + std::to_string(batch_size) + ".txt");
    std::ofstream(path) << models::config_to_text(config);
    return path;
  }

  static std::vector<std::string> vq_args(const std::string& out, const std::string& config,
                                          const std::string& optimizer, int steps) {
    return {"vq",      "--modality", "body", "--data",  data_path(),           "--config",
            config,    "--out",      out,    "--steps", std::to_string(steps), "--optimizer",
            optimizer, "--threads",  "1",    "--quiet"};
  }

  static std::vector<std::string> rank_args(std::vector<std::string> args, int rank,
                                            const std::string& store) {
    const std::vector<std::string> more = {
        "--world-size", "2",   "--rank",         std::to_string(rank),
        "--store-file", store, "--peer-timeout", "30"};
    args.insert(args.end(), more.begin(), more.end());
    return args;
  }

  // Trains `args` on one process; the exit status.
  static int train_alone(const std::vector<std::string>& args, const std::string& log) {
    return finish(start(args, log), 120);
  }

  // Trains `args` as ranks 0 and 1 into one run folder; both exit statuses must be 0.
  static void train_two_ranks(const std::vector<std::string>& args, const std::string& name) {
    const std::string store = test_support::scratch_path(name + ".store");
    const Child rank1 =
        start(rank_args(args, 1, store), test_support::scratch_path(name + ".1.log"));
    const Child rank0 =
        start(rank_args(args, 0, store), test_support::scratch_path(name + ".0.log"));
    EXPECT_EQ(finish(rank0, 120), 0) << read_text(rank0.log);
    EXPECT_EQ(finish(rank1, 120), 0) << read_text(rank1.log);
  }

  static models::VqVae load_expert(const std::string& run) {
    models::VqVae expert(tiny_config().body);
    CheckpointParts parts;
    parts.modules.emplace_back("vq_body", expert.ptr().get());
    parts.torch_cpu_generator = false;
    const Result<CheckpointMeta> meta = load_checkpoint(run + "/vq_body.ckpt", parts, "vq_body");
    EXPECT_TRUE(meta.ok()) << meta.status().message();
    return expert;
  }

  // Largest |a - b| over every parameter and buffer (the EMA codebook included).
  static double max_difference(models::VqVae& a, models::VqVae& b) {
    double worst = 0.0;
    const auto compare = [&](const auto& x, const auto& y) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        worst = std::max(worst, (x[i] - y[i]).abs().max().template item<double>());
      }
    };
    compare(a->parameters(), b->parameters());
    compare(a->buffers(), b->buffers());
    return worst;
  }
};

TEST_F(DataParallelTest, TwoRanksTrainTheWeightsOfOneProcessWithTheWholeBatch) {
  const std::string config = sgd_config();
  const std::string alone = test_support::scratch_folder("alone");
  const std::string ranks = test_support::scratch_folder("ranks");
  const std::string half = test_support::scratch_folder("half");
  ASSERT_EQ(train_alone(vq_args(alone, config, "sgd", 20), alone + "/log"), 0)
      << read_text(alone + "/log");
  train_two_ranks(vq_args(ranks, config, "sgd", 20), "ranks");

  models::VqVae one = load_expert(alone), two = load_expert(ranks);
  EXPECT_LE(max_difference(one, two), 1e-5);

  // The comparison can fail: a run on one rank's share of the batch ends elsewhere.
  ASSERT_EQ(train_alone(vq_args(half, sgd_config(3), "sgd", 20), half + "/log"), 0)
      << read_text(half + "/log");
  models::VqVae other = load_expert(half);
  EXPECT_GT(max_difference(one, other), 1e-3);

  // Rank 0 wrote the run's log: the ranks' mean losses, those of the single process.
  const std::string log_one = read_text(alone + "/vq_body_log.csv");
  const std::string log_two = read_text(ranks + "/vq_body_log.csv");
  EXPECT_EQ(std::count(log_one.begin(), log_one.end(), '\n'),
            std::count(log_two.begin(), log_two.end(), '\n'));
}

// A port the kernel just handed out (free now; the ranks take it a moment later).
int free_loopback_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof(address);
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  close(fd);
  return ok ? ntohs(address.sin_port) : 0;
}

TEST_F(DataParallelTest, TorchrunVariablesMeetAtRankZerosTcpAddress) {
  const std::string config = sgd_config();
  const std::string alone = test_support::scratch_folder("alone");
  const std::string ranks = test_support::scratch_folder("ranks");
  ASSERT_EQ(train_alone(vq_args(alone, config, "sgd", 4), alone + "/log"), 0);
  const int port = free_loopback_port();
  ASSERT_GT(port, 0);
  const auto variables = [&](int rank) {
    return std::vector<std::string>{"WORLD_SIZE=2", "RANK=" + std::to_string(rank),
                                    "MASTER_ADDR=127.0.0.1", "MASTER_PORT=" + std::to_string(port)};
  };
  const std::vector<std::string> args = vq_args(ranks, config, "sgd", 4);
  const Child rank1 = start(args, test_support::scratch_path("1.log"), variables(1));
  const Child rank0 = start(args, test_support::scratch_path("0.log"), variables(0));
  ASSERT_EQ(finish(rank0, 120), 0) << read_text(rank0.log);
  ASSERT_EQ(finish(rank1, 120), 0) << read_text(rank1.log);
  EXPECT_NE(read_text(rank1.log).find("rank 1 of 2"), std::string::npos) << read_text(rank1.log);
  models::VqVae one = load_expert(alone), two = load_expert(ranks);
  EXPECT_LE(max_difference(one, two), 1e-5);
}

// Every tensor of a checkpoint's modules (parameters and buffers), by "module_<name>.<path>".
void collect_tensors(torch::serialize::InputArchive& archive, const std::string& prefix,
                     std::map<std::string, torch::Tensor>* out) {
  for (const std::string& key : archive.keys()) {
    torch::Tensor tensor;
    if (archive.try_read(key, tensor)) {
      (*out)[prefix + key] = tensor;
      continue;
    }
    torch::serialize::InputArchive child;
    if (archive.try_read(key, child)) collect_tensors(child, prefix + key + ".", out);
  }
}

std::map<std::string, torch::Tensor> module_tensors(const std::string& checkpoint) {
  torch::serialize::InputArchive archive;
  archive.load_from(checkpoint);
  std::map<std::string, torch::Tensor> tensors;
  for (const std::string& key : archive.keys()) {
    if (key.rfind("module_", 0) != 0) continue;
    torch::serialize::InputArchive module;
    archive.read(key, module);
    collect_tensors(module, key + ".", &tensors);
  }
  return tensors;
}

TEST_F(DataParallelTest, AllStagesOnTwoRanksTrainWhatOneProcessTrains) {
  const std::string config = sgd_config();
  const std::string alone = test_support::scratch_folder("alone");
  const std::string ranks = test_support::scratch_folder("ranks");
  const auto all_args = [&](const std::string& out) {
    return std::vector<std::string>{"all",   "--data",    data_path(), "--config", config,
                                    "--out", out,         "--steps",   "6",        "--optimizer",
                                    "sgd",   "--threads", "1",         "--quiet"};
  };
  ASSERT_EQ(train_alone(all_args(alone), alone + "/log"), 0) << read_text(alone + "/log");
  train_two_ranks(all_args(ranks), "ranks");
  // The tiny config trains the text encoder, the GPT with dropout, token corruption and the
  // consistency loss (InfoNCE across the batch), hand and face branches with masks.
  for (const char* stage : {"vq_body", "vq_hand", "vq_face", "text", "gpt"}) {
    const std::map<std::string, torch::Tensor> one = module_tensors(alone + "/" + stage + ".ckpt");
    const std::map<std::string, torch::Tensor> two = module_tensors(ranks + "/" + stage + ".ckpt");
    ASSERT_EQ(one.size(), two.size()) << stage;
    ASSERT_FALSE(one.empty()) << stage;
    double worst = 0.0;
    std::string where;
    for (const auto& [name, tensor] : one) {
      ASSERT_EQ(two.count(name), 1u) << name;
      if (tensor.numel() == 0) continue;
      const double difference =
          (tensor.to(torch::kDouble) - two.at(name).to(torch::kDouble)).abs().max().item<double>();
      if (difference > worst) {
        worst = difference;
        where = name;
      }
    }
    EXPECT_LE(worst, 1e-5) << stage << ": " << where;
  }
}

// AdamW's first moment after one step is (1 - beta1) times the gradient it was given: read
// from a checkpoint into the stage's own parameters (the trainer's order).
template <typename Stage>
std::vector<torch::Tensor> first_moments(Stage& stage, const std::string& checkpoint) {
  torch::optim::AdamW optimizer(stage.parameters());
  CheckpointParts parts;
  stage.add_checkpoint_parts(&parts);
  parts.optimizers.emplace_back("main", &optimizer);
  parts.torch_cpu_generator = false;
  const Result<CheckpointMeta> meta = load_checkpoint(checkpoint, parts, stage.name());
  EXPECT_TRUE(meta.ok()) << meta.status().message();
  std::vector<torch::Tensor> moments;
  for (const torch::Tensor& parameter : stage.parameters()) {
    const auto found =
        optimizer.state().find(c10::guts::to_string(parameter.unsafeGetTensorImpl()));
    if (found == optimizer.state().end()) {
      ADD_FAILURE() << "no AdamW state for a parameter of " << stage.name();
      continue;
    }
    moments.push_back(
        static_cast<torch::optim::AdamWParamState&>(*found->second).exp_avg().clone());
  }
  return moments;
}

// Relative to each parameter's gradient, floored at a thousandth of the whole gradient: some
// gradients are exactly zero in exact arithmetic (an attention key's bias: softmax ignores a
// shift) and rounding noise in floating point, which two batch splits round differently.
void expect_same_gradients(const std::vector<torch::Tensor>& one,
                           const std::vector<torch::Tensor>& two, const char* stage) {
  ASSERT_EQ(one.size(), two.size()) << stage;
  ASSERT_FALSE(one.empty()) << stage;
  double total = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < one.size(); ++i) {
    total += one[i].pow(2).sum().item<double>();
    difference += (one[i] - two[i]).pow(2).sum().item<double>();
  }
  total = std::sqrt(total);
  ASSERT_GT(total, 0.0) << stage;
  EXPECT_LE(std::sqrt(difference) / total, 1e-5) << stage;
  for (std::size_t i = 0; i < one.size(); ++i) {
    const double scale = std::max(one[i].norm().item<double>(), 1e-3 * total);
    EXPECT_LE((one[i] - two[i]).norm().item<double>() / scale, 1e-5) << stage << " parameter " << i;
  }
}

TEST_F(DataParallelTest, FirstAdamWStepAveragesTheGradientsOfTheWholeBatch) {
  const std::string experts = test_support::scratch_folder("experts");
  for (const char* modality : {"body", "hand", "face"}) {
    std::vector<std::string> args = vq_args(experts, config_path(), "adamw", 2);
    args[2] = modality;
    ASSERT_EQ(train_alone(args, experts + "/log"), 0) << read_text(experts + "/log");
  }
  const std::string alone = test_support::scratch_folder("alone");
  const std::string ranks = test_support::scratch_folder("ranks");
  for (const std::string& run : {alone, ranks}) {
    for (const char* modality : {"body", "hand", "face"}) {
      std::filesystem::copy_file(experts + "/vq_" + modality + ".ckpt",
                                 run + "/vq_" + modality + ".ckpt");
    }
  }
  const auto gpt_args = [&](const std::string& out) {
    return std::vector<std::string>{"gpt",   "--data",    data_path(), "--config", config_path(),
                                    "--out", out,         "--steps",   "1",        "--optimizer",
                                    "adamw", "--threads", "1",         "--quiet"};
  };
  ASSERT_EQ(train_alone(gpt_args(alone), alone + "/log"), 0) << read_text(alone + "/log");
  train_two_ranks(gpt_args(ranks), "gpt");
  const std::string vq_alone = test_support::scratch_folder("vq_alone");
  const std::string vq_ranks = test_support::scratch_folder("vq_ranks");
  ASSERT_EQ(train_alone(vq_args(vq_alone, config_path(), "adamw", 1), vq_alone + "/log"), 0);
  train_two_ranks(vq_args(vq_ranks, config_path(), "adamw", 1), "vq");

  Result<data::PackedDataset> dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok()) << dataset.status().message();
  VqStageOptions vq;
  vq.dataset = &dataset.value();
  vq.config = tiny_config();
  Result<std::unique_ptr<VqStage>> vq_stage = VqStage::create(vq);
  ASSERT_TRUE(vq_stage.ok()) << vq_stage.status().message();
  expect_same_gradients(first_moments(**vq_stage, vq_alone + "/vq_body.ckpt"),
                        first_moments(**vq_stage, vq_ranks + "/vq_body.ckpt"), "vq_body");

  GptStageOptions gpt;
  gpt.dataset = &dataset.value();
  gpt.config = tiny_config();
  gpt.run_dir = alone;
  Result<std::unique_ptr<GptStage>> gpt_stage = GptStage::create(gpt);
  ASSERT_TRUE(gpt_stage.ok()) << gpt_stage.status().message();
  expect_same_gradients(first_moments(**gpt_stage, alone + "/gpt.ckpt"),
                        first_moments(**gpt_stage, ranks + "/gpt.ckpt"), "gpt");
}

TEST_F(DataParallelTest, KillingOneRankStopsTheOtherWithAMessageAndKeepsTheCheckpoint) {
  const std::string run = test_support::scratch_folder("run");
  const std::string store = test_support::scratch_path("kill.store");
  std::vector<std::string> args = vq_args(run, config_path(), "adamw", 1000000);
  args.insert(args.end(), {"--checkpoint-every", "3", "--validate-every", "1000000"});
  const Child rank1 = start(rank_args(args, 1, store), test_support::scratch_path("1.log"));
  const Child rank0 = start(rank_args(args, 0, store), test_support::scratch_path("0.log"));
  const std::string checkpoint = run + "/vq_body.ckpt";
  ASSERT_TRUE(appears(checkpoint, 120)) << read_text(rank0.log);
  kill(rank1.pid, SIGKILL);
  finish(rank1, 30);

  // Well inside --peer-timeout 30: a closed connection is noticed at once.
  EXPECT_EQ(finish(rank0, 25), 1);
  const std::string message = read_text(rank0.log);
  EXPECT_NE(message.find("rank 0 of 2"), std::string::npos) << message;
  EXPECT_NE(message.find("another rank died or stopped answering"), std::string::npos) << message;

  const Result<CheckpointMeta> meta = read_checkpoint_meta(checkpoint);
  ASSERT_TRUE(meta.ok()) << meta.status().message();
  EXPECT_GE(meta->step, 3);
  EXPECT_EQ(meta->notes.at("world_size"), "2");
  load_expert(run);  // the parts load (EXPECTs inside)
}

TEST_F(DataParallelTest, AHungRankMakesTheOtherStopAfterThePeerTimeout) {
  const std::string run = test_support::scratch_folder("run");
  const std::string store = test_support::scratch_path("hang.store");
  std::vector<std::string> args = vq_args(run, config_path(), "adamw", 1000000);
  args.insert(args.end(), {"--checkpoint-every", "3", "--validate-every", "1000000"});
  const auto with_timeout = [](std::vector<std::string> a) {
    a.back() = "3";  // --peer-timeout 3
    return a;
  };
  const Child rank1 =
      start(with_timeout(rank_args(args, 1, store)), test_support::scratch_path("1.log"));
  const Child rank0 =
      start(with_timeout(rank_args(args, 0, store)), test_support::scratch_path("0.log"));
  const std::string checkpoint = run + "/vq_body.ckpt";
  ASSERT_TRUE(appears(checkpoint, 120)) << read_text(rank0.log);
  kill(rank1.pid, SIGSTOP);  // alive, connected, silent
  EXPECT_EQ(finish(rank0, 60), 1);
  kill(rank1.pid, SIGKILL);
  finish(rank1, 30);
  const std::string message = read_text(rank0.log);
  EXPECT_NE(message.find("rank 0 of 2"), std::string::npos) << message;
  EXPECT_NE(message.find("(--peer-timeout 3 s)"), std::string::npos) << message;
  EXPECT_TRUE(read_checkpoint_meta(checkpoint).ok());
}

TEST_F(DataParallelTest, ResumingOnTheSameRanksGoesOnAsOneUninterruptedRun) {
  const std::string config = sgd_config();
  const std::string alone = test_support::scratch_folder("alone");
  const std::string ranks = test_support::scratch_folder("ranks");
  ASSERT_EQ(train_alone(vq_args(alone, config, "sgd", 8), alone + "/log"), 0);
  train_two_ranks(vq_args(ranks, config, "sgd", 3), "first");
  std::vector<std::string> more = vq_args(ranks, config, "sgd", 8);
  more.push_back("--resume");
  train_two_ranks(more, "second");
  models::VqVae one = load_expert(alone), two = load_expert(ranks);
  EXPECT_LE(max_difference(one, two), 1e-5);
  const std::string log = read_text(ranks + "/vq_body_log.csv");
  EXPECT_NE(log.find("\n8,train,"), std::string::npos) << log;
  EXPECT_EQ(log.find("\n9,train,"), std::string::npos) << log;
}

TEST_F(DataParallelTest, ARankWhosePeerNeverComesStopsAfterThePeerTimeout) {
  const std::string run = test_support::scratch_folder("run");
  std::vector<std::string> args = rank_args(vq_args(run, config_path(), "adamw", 5), 0,
                                            test_support::scratch_path("lonely.store"));
  args.back() = "2";  // --peer-timeout 2
  const Child rank0 = start(args, test_support::scratch_path("0.log"));
  EXPECT_EQ(finish(rank0, 60), 1);
  const std::string message = read_text(rank0.log);
  EXPECT_NE(message.find("joining the group through --store-file"), std::string::npos) << message;
  EXPECT_FALSE(std::filesystem::exists(run + "/vq_body.ckpt"));
}

TEST_F(DataParallelTest, ResumingOnAnotherWorldSizeIsRefused) {
  const std::string run = test_support::scratch_folder("run");
  train_two_ranks(vq_args(run, config_path(), "adamw", 2), "ranks");
  std::vector<std::string> args = vq_args(run, config_path(), "adamw", 4);
  args.push_back("--resume");
  const std::string log = test_support::scratch_path("resume.log");
  EXPECT_EQ(train_alone(args, log), 1);
  EXPECT_NE(read_text(log).find("--world-size 2; resume with the same"), std::string::npos)
      << read_text(log);
}

TEST_F(DataParallelTest, OptionsThatCannotMakeAGroupAreUsageErrors) {
  const std::string run = test_support::scratch_folder("run");
  const std::string log = test_support::scratch_path("usage.log");
  std::vector<std::string> args = vq_args(run, config_path(), "adamw", 2);
  args.insert(args.end(), {"--world-size", "2", "--rank", "0"});
  EXPECT_EQ(train_alone(args, log), 2);
  EXPECT_NE(read_text(log).find("needs one of --master HOST:PORT"), std::string::npos)
      << read_text(log);

  args = vq_args(run, config_path(), "adamw", 2);
  args.insert(args.end(), {"--world-size", "2", "--rank", "2", "--master", "127.0.0.1:1"});
  EXPECT_EQ(train_alone(args, log), 2);
  EXPECT_NE(read_text(log).find("--rank 2 is not in [0, 2)"), std::string::npos) << read_text(log);

  // Refused before waiting for three peers that would never get an equal share.
  args = vq_args(run, config_path(), "adamw", 2);
  args.insert(args.end(), {"--world-size", "4", "--rank", "0", "--store-file",
                           test_support::scratch_path("four.store")});
  EXPECT_EQ(train_alone(args, log), 1);
  EXPECT_NE(read_text(log).find("optim.batch_size 6 is not a multiple of --world-size 4"),
            std::string::npos)
      << read_text(log);

  args = vq_args(run, config_path(), "adamw", 2);
  args.insert(args.end(), {"--world-size", "2", "--rank", "0", "--local-rank", "-1", "--master",
                           "127.0.0.1:1"});
  EXPECT_EQ(train_alone(args, log), 2);
  EXPECT_NE(read_text(log).find("--local-rank '-1' is not a rank count"), std::string::npos)
      << read_text(log);
}

TEST_F(DataParallelTest, ACudaRankWithoutCudaIsRefusedBeforeWaitingForItsPeers) {
  if (torch::cuda::is_available()) GTEST_SKIP() << "this LibTorch has CUDA";
  // Without the check before the rendezvous it would wait the whole --peer-timeout (300 s) for
  // a peer that never comes.
  const std::string run = test_support::scratch_folder("run");
  const std::string log = test_support::scratch_path("cuda.log");
  std::vector<std::string> args = vq_args(run, config_path(), "adamw", 2);
  args.insert(args.end(), {"--device", "cuda", "--world-size", "2", "--rank", "1", "--local-rank",
                           "1", "--store-file", test_support::scratch_path("cuda.store")});
  EXPECT_EQ(finish(start(args, log), 60), 1);
  EXPECT_NE(read_text(log).find("--device cuda: this LibTorch has no usable CUDA device"),
            std::string::npos)
      << read_text(log);
}

}  // namespace
}  // namespace t2mx::train
