// Tests of the t2mx-train training subcommands' command lines (training/cli/train_*_command.cc),
// called in-process: --help of each prints its usage and the shared options (exit 0); usage
// errors exit 2 naming the option.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/scratch_files.h"
#include "training/eval/quality_report.h"

namespace t2mx::train_cli {
int run_train_vq(int argc, char** argv);
int run_train_text(int argc, char** argv);
int run_train_gpt(int argc, char** argv);
int run_train_all(int argc, char** argv);
int run_eval(int argc, char** argv);
int run_eval_report(int argc, char** argv);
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

namespace {

// `t2mx-train eval --json` as a run folder RUN/eval.json holds it: one generated row.
std::string write_report(const std::string& run, int captions) {
  t2mx::eval::EvalRunReport report;
  report.rows.push_back({});
  report.rows[0].name = "generated";
  report.rows[0].r_precision[0] = {0.25, 0.02, 5};
  report.captions = captions;
  report.repeats = 5;
  const std::string path = t2mx::test_support::scratch_path(run + "/eval.json");
  std::ofstream(path) << t2mx::eval::report_json(report);
  return path;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(EvalReportCommand, MergesRunsNamedByTheirFoldersAndDrawsTheFigure) {
  const std::string a = write_report("no_cl-s1", 279), b = write_report("with_cl-s1", 279);
  const std::string png = t2mx::test_support::scratch_path("ablation.png");
  testing::internal::CaptureStdout();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report,
                 {"eval-report", a, b + "=joint-s1", "--plot", png, "--order", "no_cl,joint"}),
            0);
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_NE(out.find("| no_cl-s1 | 0.250 ± 0.020 |"), std::string::npos) << out;
  EXPECT_NE(out.find("| joint |"), std::string::npos) << out;      // =NAME, not a seed group
  EXPECT_NE(out.find("| no_cl | 1 |"), std::string::npos) << out;  // over seeds
  EXPECT_EQ(read_all(png).substr(1, 3), "PNG");
}

TEST(EvalReportCommand, UnreadableOrMismatchedReportsFailNamingThemAndWriteNoFigure) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report, {"eval-report", "--help"}), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  for (const char* option : {"--plot", "--order", "--title", "GROUP-sSEED"})
    EXPECT_NE(help.find(option), std::string::npos) << option;
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report, {"eval-report"}), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("REPORT.json"), std::string::npos);

  const std::string png = t2mx::test_support::scratch_path("never.png");
  const std::string missing = t2mx::test_support::scratch_path("gone/eval.json");
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report, {"eval-report", missing, "--plot", png}), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find(missing), std::string::npos);

  const std::string a = write_report("a-s1", 279), b = write_report("b-s1", 300);
  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report, {"eval-report", a, b, "--plot", png}), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("not the same data"), std::string::npos);

  testing::internal::CaptureStderr();
  EXPECT_EQ(call(t2mx::train_cli::run_eval_report, {"eval-report", a, "--order", "a,zz"}), 1);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("'zz'"), std::string::npos);
  EXPECT_TRUE(read_all(png).empty());
}

}  // namespace
