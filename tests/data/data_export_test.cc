// `t2mx-train data export` (training/cli/data_export_command.cc), called in-process on a small
// synthetic benchmark: every format is written (.glb .bvh .npz .npy .png, by their magic bytes),
// a sample is found by index or caption, --json names its id, source, modalities, caption and
// labels and the output; usage errors exit 2 and failures 1, on stderr. Torch-free, so it runs
// under the sanitizers too.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/support/scratch_files.h"
#include "training/data/synth/synth_dataset_writer.h"

namespace t2mx::train_cli {
int run_data_export(int argc, char** argv);
}  // namespace t2mx::train_cli

namespace t2mx::data {
namespace {

struct CommandRun {
  int status = -1;
  std::string out, err;
};

CommandRun export_command(std::vector<std::string> args) {
  args.insert(args.begin(), "export");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  CommandRun r;
  r.status = train_cli::run_data_export(static_cast<int>(argv.size()), argv.data());
  r.out = testing::internal::GetCapturedStdout();
  r.err = testing::internal::GetCapturedStderr();
  return r;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A small body + hands benchmark, written once per test process.
const std::string& dataset() {
  static const std::string path = [] {
    const std::string p = test_support::scratch_path("synth.t2mxdata");
    synth::SynthOptions options;
    options.seed = 3;
    options.subsets = {synth::SynthSubset::kBodyHandHighQuality};
    synth::SynthWriteOptions write;
    write.path = p;
    write.count = 6;
    write.threads = 1;
    EXPECT_TRUE(synth::write_synth_dataset(options, write).is_ok());
    return p;
  }();
  return path;
}

// The first string of the "texts" list of a --json line.
std::string first_text(const std::string& json) {
  const std::string key = "\"texts\": [\"";
  const std::size_t at = json.find(key);
  if (at == std::string::npos) return "";
  const std::size_t begin = at + key.size();
  return json.substr(begin, json.find('"', begin) - begin);
}

TEST(DataExport, WritesASampleInEveryFormatWithItsCaptionAndLabels) {
  const struct {
    const char* suffix;
    std::string magic;
  } formats[] = {{".glb", "glTF"},
                 {".bvh", "HIERARCHY"},
                 {".npz", "PK"},
                 {".npy", "\x93NUMPY"},
                 {".png", "\x89PNG"}};
  for (const auto& format : formats) {
    const std::string out = test_support::scratch_path(std::string("sample2") + format.suffix);
    const CommandRun r = export_command({dataset(), "--index", "2", "-o", out, "--json"});
    ASSERT_EQ(r.status, 0) << format.suffix << ": " << r.err;
    EXPECT_EQ(slurp(out).compare(0, format.magic.size(), format.magic), 0) << format.suffix;
    for (const std::string& expected : {std::string("\"index\": 2, \"id\": \"synth_00000002\""),
                                        std::string("\"source\": \"synth/body_hand\""),
                                        std::string("\"modalities\": [\"body\", \"hand\"]"),
                                        std::string("{\"track\": \"body_action\", \"label\": "),
                                        "\"output\": \"" + out + "\"}"}) {
      EXPECT_NE(r.out.find(expected), std::string::npos) << expected << " in " << r.out;
    }
  }
}

TEST(DataExport, FindsASampleByItsCaptionAndReportsCaptionAndLabels) {
  const CommandRun four = export_command(
      {dataset(), "--index", "4", "-o", test_support::scratch_path("4.bvh"), "--json"});
  ASSERT_EQ(four.status, 0) << four.err;
  const std::string caption = first_text(four.out);
  ASSERT_FALSE(caption.empty()) << four.out;
  const CommandRun matched = export_command(
      {dataset(), "--match", caption, "-o", test_support::scratch_path("match.bvh")});
  ASSERT_EQ(matched.status, 0) << matched.err;
  EXPECT_NE(matched.out.find("text: " + caption), std::string::npos) << matched.out;
  EXPECT_NE(matched.out.find("body_action "), std::string::npos) << matched.out;
  EXPECT_NE(matched.out.find(" s), intensity "), std::string::npos) << matched.out;
}

TEST(DataExport, UsageErrorsExitTwoAndFailuresOneOnStderr) {
  const CommandRun help = export_command({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("usage: t2mx-train data export PACKED (--index N | --match TEXT)"),
            std::string::npos);
  const std::string out = test_support::scratch_path("x.bvh");
  const std::vector<std::vector<std::string>> usage_errors = {
      {dataset(), "-o", out},                                  // neither --index nor --match
      {dataset(), "--index", "0", "--match", "a", "-o", out},  // both
      {dataset(), "--index", "0", "-o", test_support::scratch_path("x.obj")},
      {dataset(), "--index", "first", "-o", out},
      {"--index", "0", "-o", out},  // no PACKED
      {dataset(), "--index", "0"},  // no output
  };
  for (const std::vector<std::string>& args : usage_errors) {
    const CommandRun r = export_command(args);
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_NE(r.err.find("usage:"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const CommandRun far = export_command({dataset(), "--index", "6", "-o", out});
  EXPECT_EQ(far.status, 1);
  EXPECT_NE(far.err.find("has 6 samples"), std::string::npos) << far.err;
  const CommandRun none = export_command({dataset(), "--match", "zebra", "-o", out});
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.err.find("zebra"), std::string::npos) << none.err;
  const CommandRun missing =
      export_command({test_support::scratch_path("none.t2mxdata"), "--index", "0", "-o", out});
  EXPECT_EQ(missing.status, 1);
  EXPECT_FALSE(missing.err.empty());
}

}  // namespace
}  // namespace t2mx::data
