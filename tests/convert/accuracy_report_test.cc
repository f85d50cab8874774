// `t2mx-convert model --report`: what int8 costs against the float model, on a run the test
// trains. The report's counts are recomputed here from its own inputs (the two files, the
// prompts) by stepping the runtime's GPT sessions directly; a float file against itself agrees
// everywhere with zero error; bad report options are usage errors with nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "converter/accuracy_report.h"
#include "converter/torch_import/validation_motions.h"
#include "runtime/gpt/gpt_session.h"
#include "tests/convert/convert_program.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"

namespace t2mx::converter {
namespace {

using exporter::testing::CommandResult;

using testing::convert;
using testing::read_file;

int argmax(const float* v, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i) best = v[i] > v[best] ? i : best;
  return best;
}

class AccuracyReportTest : public train::TrainedTinyRunTest<2, 5> {
 protected:
  const std::string* run_ = &run_path();
};

TEST_F(AccuracyReportTest, ItsCountsAreWhatTheRuntimesSessionsGiveOnTheSamePrompts) {
  const std::string model = test_support::scratch_path("report.t2mx");
  const std::string report = test_support::scratch_path("report.json");
  const std::string fp32 = test_support::scratch_path("report_fp32.t2mx");
  const CommandResult run =
      convert("--run " + *run_ + " -o " + model + " --report " + report + " --report-prompts 3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("agree first16"), std::string::npos) << run.output;  // the table
  ASSERT_EQ(convert("--run " + *run_ + " -o " + fp32 + " --fp32").exit_code, 0);

  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["prompts"], 3);
  EXPECT_EQ(j["file_bytes"], std::filesystem::file_size(model));
  ASSERT_EQ(j["branches"].size(), 3u);
  ASSERT_EQ(j["decoders"].size(), 3u);

  // Recomputed: teacher-forced on the float file's greedy body tokens, positions < 16.
  gpt::testing::LoadedModel f(read_file(fp32)), q(read_file(model));
  ASSERT_TRUE(f.ok() && q.ok());
  const std::vector<std::string> prompts = benchmark_prompts(3);
  std::vector<int> positions(3, 0), agree(3, 0);
  for (const std::string& prompt : prompts) {
    auto fs = gpt::GptSession::create(f.gpt(), nullptr);
    auto qs = gpt::GptSession::create(q.gpt(), nullptr);
    ASSERT_TRUE(fs->begin(prompt, nullptr).is_ok() && qs->begin(prompt, nullptr).is_ok());
    int input = -1;
    for (int t = 0; t < 16 && t < f.gpt().max_tokens(); ++t) {
      gpt::StepLogits fl, ql;
      ASSERT_TRUE(fs->step(input, &fl).is_ok() && qs->step(input, &ql).is_ok());
      for (int b = 0; b < 3; ++b) {
        ++positions[b];
        agree[b] += argmax(fl.branch[b], fl.count) == argmax(ql.branch[b], ql.count);
      }
      input = argmax(fl.branch[0], fl.count);
      if (input == f.gpt().end_token()) break;
    }
  }
  for (int b = 0; b < 3; ++b) {
    const nlohmann::json& branch = j["branches"][b];
    EXPECT_EQ(branch["positions_first_16"], positions[b]) << branch;
    EXPECT_DOUBLE_EQ(branch["greedy_agreement_first_16"].get<double>(),
                     static_cast<double>(agree[b]) / positions[b])
        << branch;
    EXPECT_GE(branch["kl_whole"].get<double>(), 0.0);
  }
  for (const nlohmann::json& d : j["decoders"]) EXPECT_GT(d["frames"].get<int>(), 0) << d;
}

TEST_F(AccuracyReportTest, AFloatFileAgainstItselfAgreesEverywhereWithNoError) {
  const std::string fp32 = test_support::scratch_path("self_fp32.t2mx");
  ASSERT_EQ(convert("--run " + *run_ + " -o " + fp32 + " --fp32").exit_code, 0);
  gpt::testing::LoadedModel f(read_file(fp32));
  ASSERT_TRUE(f.ok());
  AccuracyOptions options;
  options.prompts = benchmark_prompts(2);
  auto report = measure_accuracy(f.model(), f.model(), options);
  ASSERT_TRUE(report.ok()) << report.status().message();
  for (const BranchAccuracy& b : report->branches) {
    EXPECT_GT(b.positions_all, 0);
    EXPECT_EQ(b.agree_all, b.positions_all) << b.name;
    EXPECT_EQ(b.kl_all, 0.0) << b.name;
  }
  EXPECT_EQ(report->branches[0].sequences_equal, 2);
  ASSERT_EQ(report->decoders.size(), 3u);
  for (const DecoderAccuracy& d : report->decoders) {
    EXPECT_GT(d.frames, 0) << d.modality;
    EXPECT_LE(d.mpjpe_mm, 0.0) << d.modality;  // 0, or -1 (not applicable) for the face
    EXPECT_EQ(d.rotation_deg, 0.0) << d.modality;
  }
}

TEST(AccuracyReport, BenchmarkPromptsAreDeterministicAndNameThreePartsEach) {
  const std::vector<std::string> a = benchmark_prompts(120), b = benchmark_prompts(120);
  ASSERT_EQ(a.size(), 120u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[0], "a person walks forward, opens the left hand and looks angry");
}

TEST_F(AccuracyReportTest, LayersBelowMinSqnrAreKeptFp16AndNamed) {
  const std::string model = test_support::scratch_path("kept.t2mx");
  const std::string report = test_support::scratch_path("kept.json");
  // No int8 layer reaches 1000 dB: every measured one is kept, and named.
  const CommandResult run = convert("--run " + *run_ + " -o " + model + " --report " + report +
                                    " --report-prompts 2 --min-sqnr 1000");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  std::vector<std::string> measured;
  for (const nlohmann::json& l : j["layers"]) {
    if (l["int8"].get<bool>() && l["values"].get<long long>() > 0) {
      measured.push_back(l["path"]);
      EXPECT_TRUE(l["kept_float"].get<bool>()) << l;
      EXPECT_LT(l["sqnr_db"].get<double>(), 1000.0) << l;
    }
  }
  ASSERT_GT(measured.size(), 10u);
  EXPECT_EQ(j["kept_float"].get<std::vector<std::string>>(), measured);
  EXPECT_NE(run.output.find("gpt.cond_projection"), std::string::npos) << run.output;
  gpt::testing::LoadedModel kept(read_file(model));
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept.model().gpt().cond_projection()->weight()->dtype(), fb::DType::FP16);
  EXPECT_EQ(kept.model().gpt().base_blocks()->Get(0)->attn()->query()->weight()->dtype(),
            fb::DType::FP16);
  // Every int8 layer of the default conversion is measured, and at 0 dB none is kept.
  const std::string none = test_support::scratch_path("none.json");
  ASSERT_EQ(convert("--run " + *run_ + " -o " + model + " --report " + none +
                    " --report-prompts 2 --min-sqnr 0")
                .exit_code,
            0);
  std::ifstream in2(none);
  const nlohmann::json j2 = nlohmann::json::parse(in2, nullptr, false);
  EXPECT_TRUE(j2["kept_float"].empty());
  for (const nlohmann::json& l : j2["layers"]) {
    EXPECT_TRUE(l["int8"].get<bool>()) << l;
    EXPECT_GT(l["values"].get<long long>(), 0) << l;  // the observer saw every layer
  }
}

TEST_F(AccuracyReportTest, BadReportOptionsAreUsageErrorsAndWriteNothing) {
  const std::string model = test_support::scratch_path("bad_report.t2mx");
  EXPECT_EQ(convert("--run " + *run_ + " -o " + model + " --report").exit_code, 2);
  EXPECT_EQ(
      convert("--run " + *run_ + " -o " + model + " --report r.json --report-prompts 0").exit_code,
      2);
  EXPECT_EQ(convert("--run " + *run_ + " -o " + model + " --report " + model).exit_code, 2);
  EXPECT_EQ(convert("--run " + *run_ + " -o " + model + " --min-sqnr 20").exit_code, 2);
  EXPECT_EQ(convert("--run " + *run_ + " -o " + model + " --report r.json --min-sqnr -3").exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(model));
}

TEST_F(AccuracyReportTest, SensitivityMeasuresEveryInt8LayerAloneAndNeedsTheReport) {
  const std::string model = test_support::scratch_path("sensitivity.t2mx");
  const std::string report = test_support::scratch_path("sensitivity.json");
  const CommandResult refused = convert("--run " + *run_ + " -o " + model + " --sensitivity");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--sensitivity needs --report"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(model));

  const CommandResult run = convert("--run " + *run_ + " -o " + model + " --report " + report +
                                    " --report-prompts 2 --sensitivity");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("one layer int8 alone"), std::string::npos) << run.output;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  int measured = 0;
  for (const nlohmann::json& l : j["layers"]) {
    // Decoder convolutions change no token: measured for the GPT's and text encoder's layers.
    const bool dense = l["path"].get<std::string>().rfind("modalities.", 0) != 0;
    if (!l["int8"].get<bool>() || !dense) {
      EXPECT_TRUE(l["alone_agreement_first_16"].is_null()) << l;
      continue;
    }
    const double alone = l["alone_agreement_first_16"].get<double>();
    EXPECT_GE(alone, 0.0) << l;
    EXPECT_LE(alone, 1.0) << l;
    ++measured;
  }
  EXPECT_GT(measured, 0);
}

TEST_F(AccuracyReportTest, EveryDecoderConvolutionHasAnSqnrUnderItsWrittenPath) {
  const std::string model = test_support::scratch_path("convs.t2mx");
  const std::string report = test_support::scratch_path("convs.json");
  const CommandResult run = convert("--run " + *run_ + " -o " + model + " --report " + report +
                                    " --report-prompts 2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // The --json summary names every written layer; each decoder conv there has an SQNR entry.
  const std::size_t brace = run.output.rfind("{\"output\"");
  ASSERT_NE(brace, std::string::npos) << run.output;
  const nlohmann::json summary =
      nlohmann::json::parse(run.output.substr(brace), nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(summary.is_object()) << run.output;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  std::vector<std::string> measured;
  for (const nlohmann::json& l : j["layers"]) {
    const std::string path = l["path"];
    if (path.rfind("modalities.", 0) != 0) continue;
    EXPECT_TRUE(l["int8"].get<bool>()) << l;
    EXPECT_GT(l["values"].get<long long>(), 0) << l;
    EXPECT_GT(l["sqnr_db"].get<double>(), 10.0) << l;
    measured.push_back(path);
  }
  int convs = 0;
  for (const nlohmann::json& l : summary["layers"]) {
    const std::string path = l["path"];
    if (path.find(".decoder.") == std::string::npos) continue;
    ++convs;
    EXPECT_NE(std::find(measured.begin(), measured.end(), path), measured.end()) << path;
  }
  EXPECT_GT(convs, 0);
  EXPECT_EQ(static_cast<std::size_t>(convs), measured.size());
}

TEST_F(AccuracyReportTest, WithDataTheDecodersAreMeasuredOnTheValidationMotions) {
  const std::string model = test_support::scratch_path("validation.t2mx");
  const std::string report = test_support::scratch_path("validation.json");
  const CommandResult run =
      convert("--run " + *run_ + " -o " + model + " --report " + report +
              " --report-prompts 2 --data " + data_path() + " --report-motions 5");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  // Recomputed: the same motions through the run's experts; frames are 4 per body token.
  auto motions = validation_motions(*run_, data_path(), 5);
  ASSERT_TRUE(motions.ok()) << motions.status().message();
  ASSERT_FALSE(motions->motions.empty());
  EXPECT_EQ(j["decoder_motions"], motions->motions.size());
  EXPECT_NE(j["decoder_source"].get<std::string>().find("validation motions"), std::string::npos);
  int frames[3] = {0, 0, 0};
  for (const auto& m : motions->motions) {
    for (int p = 0; p < 3; ++p) {
      if (!m[static_cast<std::size_t>(p)].empty()) frames[p] += 4 * static_cast<int>(m[0].size());
    }
  }
  ASSERT_EQ(j["decoders"].size(), 3u);
  for (int p = 0; p < 3; ++p) EXPECT_EQ(j["decoders"][p]["frames"], frames[p]) << p;
}

}  // namespace
}  // namespace t2mx::converter
