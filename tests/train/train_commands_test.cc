// Tests of the t2mx-train training subcommands' command lines (training/cli/train_*_command.cc),
// called in-process: --help of each prints its usage and the shared options (exit 0); usage
// errors exit 2 naming the option.
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace t2mx::train_cli {
int run_train_vq(int argc, char** argv);
int run_train_text(int argc, char** argv);
int run_train_gpt(int argc, char** argv);
int run_train_all(int argc, char** argv);
int run_eval(int argc, char** argv);
}  // namespace t2mx::train_cli

namespace {

using Command = int (*)(int, char**);

int call(Command command, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  return command(static_cast<int>(argv.size()), argv.data());
}

struct Entry {
  const char* name;
  Command command;
};
const Entry kCommands[] = {{"vq", t2mx::train_cli::run_train_vq},
                           {"text", t2mx::train_cli::run_train_text},
                           {"gpt", t2mx::train_cli::run_train_gpt},
                           {"all", t2mx::train_cli::run_train_all}};

TEST(TrainCommands, HelpOfEverySubcommandPrintsUsageAndSharedOptions) {
  for (const Entry& entry : kCommands) {
    testing::internal::CaptureStdout();
    EXPECT_EQ(call(entry.command, {entry.name, "--help"}), 0) << entry.name;
    const std::string text = testing::internal::GetCapturedStdout();
    EXPECT_NE(text.find(std::string("usage: t2mx-train ") + entry.name), std::string::npos);
    for (const char* option :
         {"--data", "--config", "--out", "--seed", "--steps", "--device", "--resume"}) {
      EXPECT_NE(text.find(option), std::string::npos) << entry.name << " " << option;
    }
  }
}

TEST(TrainCommands, UsageErrorsExitTwoNamingTheOption) {
  for (const Entry& entry : kCommands) {
    testing::internal::CaptureStderr();
    EXPECT_EQ(call(entry.command, {entry.name, "--out", "x"}), 2) << entry.name;
    EXPECT_NE(testing::internal::GetCapturedStderr().find("--data"), std::string::npos);
    testing::internal::CaptureStderr();
    EXPECT_EQ(call(entry.command, {entry.name, "--data", "d", "--out", "x", "--steps", "zero"}), 2);
    EXPECT_NE(testing::internal::GetCapturedStderr().find("--steps"), std::string::npos);
    testing::internal::CaptureStderr();
    EXPECT_EQ(call(entry.command, {entry.name, "--data", "d", "--out", "x", "--device", "tpu"}), 2);
    EXPECT_NE(testing::internal::GetCapturedStderr().find("--device"), std::string::npos);
  }
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_train_vq, {"vq", "--data", "d", "--out", "x"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("--modality"), std::string::npos);
}

TEST(TrainCommands, CudaDeviceIsAFailureWithTheReason) {
  testing::internal::CaptureStderr();
  const int status = call(t2mx::train_cli::run_train_gpt,
                          {"gpt", "--data", "d", "--out", "x", "--device", "cuda"});
  const std::string text = testing::internal::GetCapturedStderr();
  EXPECT_EQ(status, 1);
  EXPECT_NE(text.find("torch::cuda::is_available()"), std::string::npos) << text;
}

}  // namespace

TEST(EvalCommand, HelpNamesTheBenchmarkOptionsAndBadValuesExitTwoNamingTheOption) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(call(t2mx::train_cli::run_eval, {"eval", "--help"}), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  for (const char* option : {"--rows", "--repeats", "--pairs", "--extractors", "--mm-captions"})
    EXPECT_NE(help.find(option), std::string::npos) << option;
  const std::vector<std::pair<std::vector<std::string>, const char*>> bad = {
      {{"--rows", "real,dreams"}, "--rows"},
      {{"--repeats", "0"}, "--repeats"},
      {{"--max-captions", "5"}, "--max-captions"},
      {{"--mm-generations", "1"}, "--mm-generations"},
      {{"--extractor-steps", "x"}, "--extractor-steps"}};
  for (const auto& [extra, option] : bad) {
    std::vector<std::string> args = {"eval", "--run", "r", "--data", "d"};
    args.insert(args.end(), extra.begin(), extra.end());
    testing::internal::CaptureStderr();
    EXPECT_EQ(call(t2mx::train_cli::run_eval, args), 2) << option;
    EXPECT_NE(testing::internal::GetCapturedStderr().find(option), std::string::npos) << option;
  }
  // A run folder or data file that is not there: a failure (1) naming it, before any training.
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval, {"eval", "--run", "/nonexistent/r", "--data", "d"}), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("/nonexistent/r"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval, {"eval", "--run", ".", "--data", "/nonexistent/d"}), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("/nonexistent/d"), std::string::npos);
}
