// Static activation scales (`t2mx-convert model --activations static|auto`): the range rules
// against the errors they predict, the builder's checks of the scales it is given, and the
// command on a run the test trains: same inputs give the same file, every dense int8 layer of a
// static file reads one calibrated scale, the candidates are in the report, and missing
// calibration inputs are usage errors with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "converter/activation_calibration.h"
#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_file_builder.h"
#include "tests/convert/convert_program.h"
#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"

namespace t2mx::converter {
namespace {

using exporter::testing::CommandResult;

using testing::convert;
using testing::read_file;

// Samples in a histogram the way the calibration fills one.
ActivationHistogram histogram_of(const std::vector<float>& values) {
  ActivationHistogram h;
  for (float v : values) {
    h.lo = std::min(h.lo, v);
    h.hi = std::max(h.hi, v);
  }
  h.counts.assign(ActivationHistogram::kBins, 0.0);
  const double per_bin = ActivationHistogram::kBins / (double(h.hi) - h.lo);
  for (float v : values) {
    const int bin = static_cast<int>((double(v) - h.lo) * per_bin);
    h.counts[static_cast<std::size_t>(std::clamp(bin, 0, ActivationHistogram::kBins - 1))] += 1;
  }
  h.values = static_cast<long long>(values.size());
  return h;
}

// What the runtime computes for a static input (runtime/gpt/dense_layer.cc), and its error.
double measured_mse(const std::vector<float>& values, const StaticInput& s) {
  double sum = 0.0;
  for (float v : values) {
    float q = std::nearbyint(v / s.scale) + static_cast<float>(s.zero_point);
    q = std::clamp(q, -128.0f, 127.0f);
    const double back = double(s.scale) * (q - s.zero_point);
    sum += (back - v) * (back - v);
  }
  return sum / values.size();
}

// Mostly small values and a long, thin tail (Laplace): the shape of a transformer's activations.
std::vector<float> heavy_tailed(unsigned seed) {
  std::mt19937 rng(seed);
  std::exponential_distribution<float> magnitude(1.0f);
  std::vector<float> v(50001);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = (i % 2 ? 1.0f : -1.0f) * magnitude(rng) + 0.2f;
  return v;
}

TEST(ActivationCalibration, ARangeMapsOntoTheInt8RangeWithZeroExact) {
  for (auto [lo, hi] : {std::pair{-1.5f, 3.0f}, {0.0f, 2.0f}, {-4.0f, 0.0f}, {0.5f, 2.0f}}) {
    const StaticInput s = static_scale_for_range(lo, hi);
    EXPECT_GE(s.zero_point, -128);
    EXPECT_LE(s.zero_point, 127);
    EXPECT_NEAR(s.scale * (-128 - s.zero_point), std::min(lo, 0.0f), s.scale) << lo << " " << hi;
    EXPECT_NEAR(s.scale * (127 - s.zero_point), std::max(hi, 0.0f), s.scale) << lo << " " << hi;
  }
}

TEST(ActivationCalibration, ThePredictedErrorIsTheErrorTheRuntimesRoundingMakes) {
  const std::vector<float> values = heavy_tailed(3);
  const ActivationHistogram h = histogram_of(values);
  for (auto [lo, hi] : {std::pair{h.lo, h.hi}, {-3.0f, 3.0f}, {-1.0f, 6.0f}}) {
    const double predicted = expected_quantization_mse(h, lo, hi);
    const double measured = measured_mse(values, static_scale_for_range(lo, hi));
    EXPECT_NEAR(predicted, measured, 0.15 * measured) << lo << " " << hi;
  }
}

TEST(ActivationCalibration, MseAndPercentileClipOutliersThatMinMaxKeeps) {
  const std::vector<float> values = heavy_tailed(4);
  const ActivationHistogram h = histogram_of(values);
  float lo[3], hi[3];
  const RangeMethod methods[3] = {RangeMethod::kMinMax, RangeMethod::kPercentile,
                                  RangeMethod::kMse};
  for (int m = 0; m < 3; ++m) choose_range(h, methods[m], &lo[m], &hi[m]);
  EXPECT_FLOAT_EQ(hi[0], h.hi);
  EXPECT_FLOAT_EQ(lo[0], h.lo);
  EXPECT_LT(hi[1], h.hi);
  EXPECT_LT(hi[2], h.hi);
  const double minmax = measured_mse(values, static_scale_for_range(lo[0], hi[0]));
  const double mse = measured_mse(values, static_scale_for_range(lo[2], hi[2]));
  EXPECT_LT(mse, minmax) << lo[2] << " " << hi[2];
}

TEST(ActivationCalibration, OneSidedInputsKeepTheirFloorAtZero) {
  std::vector<float> values = heavy_tailed(5);
  for (float& v : values) v = std::fabs(v);
  const ActivationHistogram h = histogram_of(values);
  for (RangeMethod m : {RangeMethod::kMinMax, RangeMethod::kPercentile, RangeMethod::kMse}) {
    float lo = 1.0f, hi = 0.0f;
    choose_range(h, m, &lo, &hi);
    EXPECT_EQ(lo, 0.0f) << range_method_name(m);
    EXPECT_EQ(static_scale_for_range(lo, hi).zero_point, -128) << range_method_name(m);
  }
}

TEST(ActivationCalibration, TheBuilderRefusesScalesForNoLayerOrOutOfRange) {
  auto source = make_example_float_model(example_config("tiny"), 1);
  ASSERT_TRUE(source.ok()) << source.status().message();
  WriteOptions write;
  write.static_inputs["gpt.base_blocks.0.attn.query"] = {0.05f, 3};
  auto built = build_model_file(*source, write);
  ASSERT_TRUE(built.ok()) << built.status().message();
  write.static_inputs["gpt.no_such_layer"] = {0.05f, 0};
  auto unknown = build_model_file(*source, write);
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(std::string(unknown.status().message()).find("gpt.no_such_layer"), std::string::npos);
  write.static_inputs.erase("gpt.no_such_layer");
  write.static_inputs["gpt.base_blocks.0.mlp.fc"] = {0.0f, 0};
  auto zero = build_model_file(*source, write);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(std::string(zero.status().message()).find("gpt.base_blocks.0.mlp.fc"),
            std::string::npos);
}

class CalibrationCommandTest : public train::TrainedTinyRunTest<2, 5> {
 protected:
  static std::string calib_file() {
    const std::string path = test_support::scratch_path("calib.txt");
    std::ofstream(path) << "# calibration texts\n\na person walks forward and smiles\n"
                        << "someone waves the right hand\nthe person squats and frowns\n";
    return path;
  }
};

TEST_F(CalibrationCommandTest, StaticScalesAreDeterministicAndEveryGptLayerReadsOne) {
  const std::string a = test_support::scratch_path("static_a.t2mx");
  const std::string b = test_support::scratch_path("static_b.t2mx");
  const std::string report = test_support::scratch_path("static.json");
  const std::string texts = calib_file();
  const CommandResult first =
      convert("--run " + run_path() + " -o " + a + " --activations static --calib " + texts +
              " --report " + report + " --report-prompts 2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  // The same inputs, the report included: a layer the report finds under --min-sqnr is kept
  // fp16 in the file, so a conversion without it may differ.
  const CommandResult second =
      convert("--run " + run_path() + " -o " + b + " --activations static --calib " + texts +
              " --report " + test_support::scratch_path("static_b.json") + " --report-prompts 2");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_EQ(read_file(a), read_file(b)) << first.output;

  const std::vector<std::uint8_t> bytes = read_file(a);
  auto m = fb::UnPackModel(bytes.data());
  ASSERT_NE(m->gpt, nullptr);
  int static_layers = 0;
  for (const auto& block : m->gpt->base_blocks) {
    for (const fb::LinearT* l :
         {block->attn->query.get(), block->attn->key.get(), block->attn->value.get(),
          block->attn->out.get(), block->mlp->fc.get(), block->mlp->proj.get()}) {
      if (l->weight->dtype != fb::DType::INT8) continue;
      EXPECT_EQ(l->input_quant->kind, fb::ActivationQuantKind::STATIC_PER_TENSOR);
      EXPECT_GT(l->input_quant->scale, 0.0f);
      EXPECT_EQ(l->bias->dtype, fb::DType::INT32);
      ++static_layers;
    }
    EXPECT_EQ(block->attn->query->input_quant->scale, block->attn->value->input_quant->scale);
  }
  EXPECT_GT(static_layers, 0);
  EXPECT_NE(m->provenance->quantization->calibration.find("3 texts from " + texts),
            std::string::npos)
      << m->provenance->quantization->calibration;

  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j["activations"], "static");
  ASSERT_EQ(j["calibration_candidates"].size(), 3u);  // minmax, percentile, mse
  int chosen = 0;
  for (const nlohmann::json& c : j["calibration_candidates"]) chosen += c["chosen"].get<bool>();
  EXPECT_EQ(chosen, 1);
}

TEST_F(CalibrationCommandTest, AutoCalibratesOnTheValidationCaptionsOfAPackedDataset) {
  const std::string out = test_support::scratch_path("auto.t2mx");
  const CommandResult run =
      convert("--run " + run_path() + " -o " + out + " --activations auto --data " + data_path() +
              " --calib-method mse --report-prompts 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<std::uint8_t> bytes = read_file(out);
  auto m = fb::UnPackModel(bytes.data());
  EXPECT_NE(m->provenance->quantization->calibration.find("validation captions"), std::string::npos)
      << m->provenance->quantization->calibration;
}

TEST_F(CalibrationCommandTest, WithDataTheDecodersConvolutionsAreCalibratedOnValidationMotions) {
  const std::string out = test_support::scratch_path("static_decoders.t2mx");
  const std::string report = test_support::scratch_path("static_decoders.json");
  const CommandResult run = convert(
      "--run " + run_path() + " -o " + out + " --activations static --calib " + calib_file() +
      " --data " + data_path() + " --report " + report + " --report-prompts 2 --report-motions 4");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::vector<std::uint8_t> bytes = read_file(out);
  auto m = fb::UnPackModel(bytes.data());
  int convs = 0;
  for (const auto& modality : m->modalities) {
    const fb::VqDecoderT& d = *modality->decoder;
    std::vector<const fb::Conv1dT*> all = {d.conv_in.get(), d.conv_mid.get(), d.conv_out.get()};
    for (const auto& stage : d.stages) {
      all.push_back(stage->conv.get());
      for (const auto& r : stage->res_blocks) {
        all.push_back(r->conv1.get());
        all.push_back(r->conv2.get());
      }
    }
    // Every motion has a body; a part no validation motion has keeps dynamic scales.
    if (modality->kind != fb::ModalityKind::BODY) continue;
    for (const fb::Conv1dT* c : all) {
      if (c->weight->dtype != fb::DType::INT8) continue;
      EXPECT_EQ(c->input_quant->kind, fb::ActivationQuantKind::STATIC_PER_TENSOR);
      ++convs;
    }
  }
  EXPECT_GT(convs, 0);
  const std::string& calibration = m->provenance->quantization->calibration;
  EXPECT_NE(calibration.find("decoders"), std::string::npos) << calibration;
  EXPECT_NE(calibration.find("validation motions"), std::string::npos) << calibration;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  ASSERT_TRUE(j.is_object());
  int decoder_candidates = 0, chosen = 0;
  for (const nlohmann::json& c : j["calibration_candidates"]) {
    if (c["scope"] != "decoders") continue;
    ++decoder_candidates;
    chosen += c["chosen"].get<bool>();
    EXPECT_GE(c["decoder_error_mm"].get<double>(), 0.0) << c;
  }
  EXPECT_EQ(decoder_candidates, 3);
  EXPECT_EQ(chosen, 1);
}

TEST_F(CalibrationCommandTest, MissingCalibrationInputsAreUsageErrorsWithNothingWritten) {
  const std::string out = test_support::scratch_path("never.t2mx");
  const std::string empty = test_support::scratch_path("empty_calib.txt");
  std::ofstream(empty) << "# only a comment\n\n";
  struct Case {
    std::string args;
    int exit_code;
    std::string says;
  };
  const Case cases[] = {
      {"--activations static", 2, "needs calibration texts: --calib PROMPTS.txt or --data"},
      {"--activations auto", 2, "needs calibration texts"},
      {"--calib " + calib_file(), 2, "need --activations static or auto"},
      {"--activations static --fp32 --calib " + calib_file(), 2, "nothing is int8"},
      {"--data " + data_path(), 2, "--data is read by --activations static|auto and --report"},
      {"--activations static --calib " + calib_file() + " --report-motions 3", 2,
       "--report-motions needs --report and --data"},
      {"--activations always", 2, "expected dynamic, static or auto"},
      {"--activations static --calib " + calib_file() + " --calib-method median", 2,
       "expected minmax, percentile, mse or best"},
      {"--activations static --calib " + empty, 1, empty + ": no calibration text"},
      {"--activations static --calib " + empty + ".missing", 1, empty + ".missing: cannot"},
  };
  for (const Case& c : cases) {
    const CommandResult r = convert("--run " + run_path() + " -o " + out + " " + c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

}  // namespace
}  // namespace t2mx::converter
