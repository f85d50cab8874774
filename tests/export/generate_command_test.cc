// `t2mx generate` on the bundled model, run in-process (also under QEMU): valid files, exact
// lengths, the same bytes for the same seed, one continuous motion across --then, sentences that
// do what the benchmark's phrasing says, and bad arguments refused with nothing written.
#include "tools/t2mx/generate_command.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "runtime/export/smplx_motion_files.h"
#include "tests/export/gltf_validator.h"
#include "tests/export/in_process_command.h"
#include "tests/support/scratch_files.h"

namespace t2mx::tools {
namespace {

using testing::CommandRun;

CommandRun generate(std::vector<std::string> args) {
  return testing::run_in_process(&generate_command, "generate", std::move(args));
}

std::vector<char> bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

motion::SmplxSequence read_motion(const std::string& path) {
  const float origin[3] = {0.0f, 0.0f, 0.0f};
  auto read = exporter::read_smplx_motion_file(path.c_str(), origin, nullptr);
  EXPECT_TRUE(read.ok()) << read.status().message();
  return read.ok() ? std::move(read).value() : motion::SmplxSequence{};
}

TEST(GenerateCommand, TheGlbOfTheBundledModelPassesTheGltfValidator) {
  std::string why;
  if (!exporter::testing::validator_available(&why)) GTEST_SKIP() << why;
  const std::string glb = test_support::scratch_path("wave.glb");
  const CommandRun r =
      generate({"a person waves the right hand and smiles", "-o", glb, "--seed", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const exporter::testing::ValidatorReport report = exporter::testing::validate_glb(glb);
  ASSERT_EQ(report.exit_code, 0) << report.raw;
  EXPECT_EQ(report.number("numErrors"), 0) << report.raw;
}

TEST(GenerateCommand, SecondsGiveExactlyThatManyFramesAndTheBvhReadsBack) {
  const std::string bvh = test_support::scratch_path("squat.bvh");
  for (const char* seconds : {"1.5", "2.1"}) {
    const CommandRun r = generate({"someone squats and frowns", "-o", bvh, "--seconds", seconds});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const motion::SmplxSequence s = read_motion(bvh);
    EXPECT_EQ(s.frames.size(), std::lround(std::stod(seconds) * 30)) << seconds;
    EXPECT_EQ(s.fps, 30.0f);
  }
}

TEST(GenerateCommand, TheSameSeedGivesTheSameBytesAndAnotherSeedAnotherMotion) {
  const std::string a = test_support::scratch_path("seed_a.npz");
  const std::string b = test_support::scratch_path("seed_b.npz");
  const std::string c = test_support::scratch_path("seed_c.npz");
  const char* text = "a person jumps, claps the hands and looks surprised";
  ASSERT_EQ(generate({text, "-o", a, "--seed", "7"}).exit_code, 0);
  ASSERT_EQ(generate({text, "-o", b, "--seed", "7"}).exit_code, 0);
  ASSERT_EQ(generate({text, "-o", c, "--seed", "8"}).exit_code, 0);
  EXPECT_EQ(bytes_of(a), bytes_of(b));
  EXPECT_NE(bytes_of(a), bytes_of(c));
}

TEST(GenerateCommand, ThenContinuesOneMotionWithoutAJump) {
  const std::string path = test_support::scratch_path("then.bvh");
  const CommandRun r = generate({"a person walks forward", "--then", "the person squats", "-o",
                                 path, "--seconds", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"sentences\":[{\"text\":\"a person walks forward\""), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\"decoder_backend\":\"t2mx\""), std::string::npos) << r.out;
  const motion::SmplxSequence s = read_motion(path);
  ASSERT_EQ(s.frames.size(), 120u);
  // No frame-to-frame root step at the seam (frame 60) larger than 10 cm (3 m/s).
  for (std::size_t t = 55; t < 65; ++t) {
    const float* p = s.frames[t - 1].translation;
    const float* q = s.frames[t].translation;
    const double step = std::hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
    EXPECT_LT(step, 0.1) << "frame " << t;
  }
}

TEST(GenerateCommand, SentencesDoWhatTheyPhraseInTwoOfThreeSeeds) {
  int walked = 0, squatted = 0;
  for (const char* seed : {"1", "2", "3"}) {
    const std::string walk = test_support::scratch_path(std::string("walk") + seed + ".bvh");
    ASSERT_EQ(generate({"a person walks forward", "-o", walk, "--seconds", "4", "--seed", seed})
                  .exit_code,
              0);
    const motion::SmplxSequence w = read_motion(walk);
    ASSERT_FALSE(w.frames.empty());
    const float* a = w.frames.front().translation;
    const float* b = w.frames.back().translation;
    walked += std::hypot(b[0] - a[0], b[2] - a[2]) >= 1.0;  // horizontal (Y up)

    const std::string squat = test_support::scratch_path(std::string("squat") + seed + ".bvh");
    ASSERT_EQ(
        generate({"a person squats", "-o", squat, "--seconds", "4", "--seed", seed}).exit_code, 0);
    const motion::SmplxSequence q = read_motion(squat);
    ASSERT_FALSE(q.frames.empty());
    float lowest = q.frames.front().translation[1];
    for (const motion::SmplxFrame& f : q.frames) lowest = std::min(lowest, f.translation[1]);
    squatted += q.frames.front().translation[1] - lowest >= 0.08f;
  }
  EXPECT_GE(walked, 2);
  EXPECT_GE(squatted, 2);
}

TEST(GenerateCommand, TheXnnpackDecoderBackendMakesTheSameMotionWithinFloatRounding) {
  // The same tokens (the GPT is the same); the decoders keep activations in float instead of
  // int8: every parameter within a few hundredths, the root within millimetres.
  const std::string own = test_support::scratch_path("own.npz");
  const std::string xnn = test_support::scratch_path("xnnpack.npz");
  const char* text = "a person squats and frowns";
  ASSERT_EQ(generate({text, "-o", own, "--seed", "2", "--seconds", "3"}).exit_code, 0);
  const CommandRun r = generate(
      {text, "-o", xnn, "--seed", "2", "--seconds", "3", "--decoder-backend", "xnnpack", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("\"decoder_backend\":\"xnnpack\""), std::string::npos) << r.out;
  const motion::SmplxSequence a = read_motion(own);
  const motion::SmplxSequence b = read_motion(xnn);
  ASSERT_EQ(a.frames.size(), 90u);
  ASSERT_EQ(b.frames.size(), a.frames.size());
  double translation = 0, pose = 0;
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      translation = std::max(
          translation, std::fabs(double(a.frames[f].translation[k]) - b.frames[f].translation[k]));
    }
    for (int j = 0; j < 21; ++j) {
      for (int k = 0; k < 3; ++k) {
        pose = std::max(
            pose, std::fabs(double(a.frames[f].body_pose[j][k]) - b.frames[f].body_pose[j][k]));
      }
    }
  }
  EXPECT_GT(pose, 0.0) << "the XNNPACK decoders did not run";
  EXPECT_LT(translation, 0.02) << "metres";
  EXPECT_LT(pose, 0.1) << "radians";
}

TEST(GenerateCommand, BadArgumentsAreUsageErrorsAndAMissingModelIsNamedWithNothingWritten) {
  const std::string out = test_support::scratch_path("never.bvh");
  const std::string missing = test_support::scratch_path("no_such_model.t2mx");
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"-o", out}, 2, "no TEXT given"},
      {{"a person walks"}, 2, "no output given"},
      {{"a person walks", "-o", out + ".txt"}, 2, ".txt"},
      {{"a person walks", "-o", out, "--seed", "-1"}, 2, "--seed takes"},
      {{"a person walks", "-o", out, "--seed", "18446744073709551616"}, 2, "--seed takes"},
      {{"a person walks", "-o", out, "--temperature", "nan"}, 2, "--temperature takes"},
      {{"a person walks", "-o", out, "--top-p", "0"}, 2, "--top-p takes"},
      {{"a person walks", "-o", out, "--top-k", "2.5"}, 2, "--top-k takes"},
      {{"a person walks", "-o", out, "--seconds", "0"}, 2, "--seconds takes"},
      {{"a person walks", "-o", out, "--seconds", "600"}, 2, "seconds per sentence"},
      {{"a person walks", "-o", out, "--preview", "x.jpg"}, 2, "--preview writes a .png"},
      {{"a person walks", "-o", out, "--frobnicate"}, 2, "unknown option --frobnicate"},
      {{"a person walks", "-o", out, "--decoder-backend", "cuda"}, 2, "t2mx or xnnpack, not cuda"},
      {{"a person walks", "again", "-o", out}, 2, "unexpected argument 'again'"},
      {{"   ", "-o", out}, 2, "sentence 1"},
      {{"a person walks", "-o", out, "--model", missing}, 1, missing},
  };
  for (const Case& c : cases) {
    const CommandRun r = generate(c.args);
    std::string joined;
    for (const std::string& a : c.args) joined += a + " ";
    EXPECT_EQ(r.exit_code, c.exit_code) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(c.says), std::string::npos) << joined << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << joined;
  }
}

TEST(GenerateCommand, ThePreviewIsAPngBesideTheMotion) {
  const std::string motion = test_support::scratch_path("preview.npy");
  const std::string png = test_support::scratch_path("preview.png");
  const CommandRun r = generate({"someone waves the left hand", "--then", "the person squats", "-o",
                                 motion, "--preview", png, "--seconds", "1"});
  if (r.exit_code == 2 && r.err.find("without Cairo") != std::string::npos) {
    GTEST_SKIP() << "a runtime-only build: " << r.err;
  }
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<char> bytes = bytes_of(png);
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(std::string(bytes.data() + 1, 3), "PNG");
  // IHDR: width and height, big-endian, at bytes 16 and 20.
  const auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned char>(bytes[at]) << 24) |
           (static_cast<unsigned char>(bytes[at + 1]) << 16) |
           (static_cast<unsigned char>(bytes[at + 2]) << 8) |
           static_cast<unsigned char>(bytes[at + 3]);
  };
  EXPECT_EQ(be32(16), 1500);
  EXPECT_GT(be32(20), 1000);
  EXPECT_TRUE(std::filesystem::exists(motion));

  // A preview that cannot be written leaves no motion either, and an existing one as it was.
  const std::string lone = test_support::scratch_path("no_preview.npy");
  const CommandRun failed = generate({"someone waves the left hand", "-o", lone, "--preview",
                                      test_support::scratch_path("missing_dir") + "/p.png"});
  EXPECT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.err.find("missing_dir"), std::string::npos) << failed.err;
  const std::vector<char> before = bytes_of(motion);
  const CommandRun kept = generate({"a person squats", "-o", motion, "--seconds", "2", "--preview",
                                    test_support::scratch_path("missing_dir") + "/p.png"});
  EXPECT_EQ(kept.exit_code, 1) << kept.err;
  EXPECT_EQ(bytes_of(motion), before);
}

TEST(GenerateCommand, HelpNamesEveryOption) {
  const CommandRun r = generate({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* option : {"--then", "--model", "--seed", "--temperature", "--top-k", "--top-p",
                             "--seconds", "--rig", "--preview", "--json", "--decoder-backend"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
}

}  // namespace
}  // namespace t2mx::tools
