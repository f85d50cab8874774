// `t2mx-train data import/stats` end to end on a small folder: exit statuses, the skipped file
// named on stderr, the packed file's Table 2 numbers in --json.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/data/data_fixtures.h"
#include "training/data/packed/packed_dataset.h"
#include "training/data/preprocess/jitter.h"

namespace t2mx::data {
namespace {

using testing::ScratchFolder;

struct CommandRun {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CommandRun run_train(const ScratchFolder& dir, const std::string& args) {
  const std::string out = dir.file("stdout.txt");
  const std::string err = dir.file("stderr.txt");
  const std::string command = std::string(T2MX_TRAIN_EXE) + " " + args + " >" + out + " 2>" + err;
  CommandRun r;
  const int raw = std::system(command.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

TEST(TrainCli, DataImportThenStatsEndToEnd) {
  ScratchFolder dir;
  testing::write_motionx_npy(dir.file("idea400/a.npy"), testing::whole_body_motion(40, 30.0f, 1));
  testing::write_text(dir.file("idea400/a.txt"), "a person walks and waves\n");
  testing::write_motionx_npy(dir.file("idea400/b.npy"), testing::whole_body_motion(31, 30.0f, 2));
  testing::write_text(dir.file("idea400/b.txt"), "someone turns left\n");
  testing::write_text(dir.file("idea400/broken.npy"), "\x93NUMPY garbage");
  const std::string packed = dir.file("out.t2mxdata");

  const CommandRun import = run_train(dir, "data import " + dir.path() + "/idea400 -o " + packed);
  ASSERT_EQ(import.status, 0) << import.err;
  EXPECT_NE(import.err.find("skipped"), std::string::npos) << import.err;
  EXPECT_NE(import.err.find("broken.npy"), std::string::npos) << import.err;
  EXPECT_NE(import.out.find("imported 4 samples (2 mirrors) from 2 of 3 files"), std::string::npos)
      << import.out;
  EXPECT_NE(import.out.find("smoothed"), std::string::npos) << import.out;  // Motion-X: lower

  const CommandRun stats = run_train(dir, "data stats " + packed + " --json");
  ASSERT_EQ(stats.status, 0) << stats.err;
  // 4 sequences of 40, 40, 31, 31 frames; texts of 5, 5, 3, 3 words.
  EXPECT_NE(stats.out.find("\"source\": \"idea400\", \"sequences\": 4, \"mirrored\": 2, "
                           "\"frames\": 142"),
            std::string::npos)
      << stats.out;
  EXPECT_NE(stats.out.find("\"words\": 16"), std::string::npos) << stats.out;
  EXPECT_NE(stats.out.find("\"modalities\": {\"body\": true, \"hand\": true, \"face\": true}"),
            std::string::npos)
      << stats.out;
  const CommandRun table = run_train(dir, "data stats " + packed);
  ASSERT_EQ(table.status, 0);
  EXPECT_NE(table.out.find("B,H,F"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("total"), std::string::npos) << table.out;

  Result<PackedDataset> opened = PackedDataset::open(packed);
  ASSERT_TRUE(opened.ok());
  EXPECT_EQ(opened->num_samples(), 4u);
  EXPECT_EQ(opened->sample(0).quality, Quality::kLower);
}

TEST(TrainCli, HelpUsageAndFailureExitStatuses) {
  ScratchFolder dir;
  for (const char* help :
       {"--help", "data --help", "data import --help", "data stats --help", "data jitter --help"}) {
    const CommandRun r = run_train(dir, help);
    EXPECT_EQ(r.status, 0) << help;
    EXPECT_NE(r.out.find("usage"), std::string::npos) << help;
  }
  EXPECT_EQ(run_train(dir, "data import").status, 2);
  EXPECT_EQ(run_train(dir, "data import x -o y --bogus").status, 2);
  EXPECT_EQ(run_train(dir, "data import x -o y --format fbx").status, 2);
  EXPECT_EQ(run_train(dir, "data frobnicate").status, 2);
  const CommandRun missing =
      run_train(dir, "data import " + dir.path() + "/nothing -o " + dir.file("o"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("nothing"), std::string::npos) << missing.err;
  testing::write_text(dir.file("bad.t2mxdata"), "T2MXPACK but not really");
  const CommandRun bad = run_train(dir, "data stats " + dir.file("bad.t2mxdata"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("header"), std::string::npos) << bad.err;
}

TEST(TrainCli, JitterSweepReportsAChosenCutoffAgainstCleanTwins) {
  ScratchFolder dir;
  const motion::SmplxSequence clean = testing::whole_body_motion(60, 30.0f, 4);
  testing::write_motionx_npy(dir.file("clean/x.npy"), clean);
  motion::SmplxSequence noisy = clean;
  std::uint32_t state = 12345;
  for (motion::SmplxFrame& f : noisy.frames) {
    for (auto& joint : f.body_pose) {
      for (float& v : joint) {
        state = state * 1664525u + 1013904223u;
        v += 0.04f * (static_cast<float>(state >> 8) / 16777216.0f - 0.5f);
      }
    }
  }
  testing::write_motionx_npy(dir.file("noisy/x.npy"), noisy);
  const CommandRun r = run_train(
      dir, "data jitter " + dir.path() + "/noisy --clean " + dir.path() + "/clean --sweep --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"motions\": 1"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"distance_to\": \"clean\""), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"chosen_cutoff_hz\": "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\"chosen_cutoff_hz\": 0}"), std::string::npos) << r.out;
}

// The default smoothing cutoff is what the sweep chooses on the synthetic benchmark's noisy
// subset (whole_body_lq against its clean twins).
TEST(TrainCli, DefaultCutoffIsWhatTheSweepChoosesOnTheBenchmarksNoisySubset) {
  ScratchFolder dir;
  const CommandRun r = run_train(dir, "data jitter --synth 10 --seed 3 --sweep --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("\"motions\": 10"), std::string::npos) << r.out;
  char chosen[64];
  std::snprintf(chosen, sizeof(chosen), "\"chosen_cutoff_hz\": %g}",
                double(kDefaultSmoothingCutoffHz));
  EXPECT_NE(r.out.find(chosen), std::string::npos) << r.out;
}

// Found by adversarial testing: `data synth --json` wrote the output path between quotes byte
// for byte, invalid JSON for a name holding a quote or a backslash. A real parser reads it back.
TEST(TrainCli, DataSynthJsonStaysValidForAnUnusualOutputName) {
  ScratchFolder dir;
  const std::string name = dir.path() + "/my \"data\" \\ \xC3\xA9t\xC3\xA9.t2mxdata";
  const CommandRun run = run_train(dir, "data synth -o '" + name + "' --count 3 --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object()) << run.out;
  EXPECT_EQ(j.value("output", std::string()), name);
  EXPECT_EQ(j.value("labels", std::string()), name + ".labels.jsonl");
  EXPECT_EQ(j.value("sequences", 0), 3);
  EXPECT_TRUE(std::ifstream(name).good());
}

}  // namespace
}  // namespace t2mx::data
