// `t2mx inspect`'s report, in-process: a good file shows every module, tensor and total; a
// bad file gives one clear error line and exit status 1.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <string>

#include "converter/model_writer/tensor_builders.h"
#include "tests/export/host_programs.h"
#include "tests/model/model_test_support.h"
#include "tests/support/scratch_files.h"
#include "tools/t2mx/model_report.h"

namespace t2mx::tools {
namespace {

std::string read_all(std::FILE* f) {
  std::rewind(f);
  std::string s;
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) s.append(buf, n);
  return s;
}

struct Captured {
  int status;
  std::string out, err;
};

Captured inspect(const std::string& path, ReportFormat format) {
  std::FILE* out = std::tmpfile();
  std::FILE* err = std::tmpfile();
  Captured c;
  c.status = inspect_model_file(path.c_str(), format, out, err);
  c.out = read_all(out);
  c.err = read_all(err);
  std::fclose(out);
  std::fclose(err);
  return c;
}

std::string write_tiny(const char* name) {
  const std::string path = test_support::scratch_path(name);
  EXPECT_TRUE(converter::write_model_file(path, *model::testing::tiny_model(4)).is_ok());
  return path;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(InspectReport, TextShowsHeaderProvenanceModulesTensorsAndTotals) {
  const std::string path = write_tiny("inspect_text.t2mx");
  const Captured c = inspect(path, ReportFormat::kText);
  EXPECT_EQ(c.status, 0);
  EXPECT_TRUE(c.err.empty()) << c.err;
  EXPECT_TRUE(has(c.out, "identifier T2MX, schema 2.0"));
  EXPECT_TRUE(has(c.out, "RANDOM (not trained), seed 4"));
  EXPECT_TRUE(has(c.out, "seeded random weights (t2mx-convert example --config tiny --seed 4)"));
  EXPECT_TRUE(has(c.out, "fps 30, downsampling 4"));
  EXPECT_TRUE(has(c.out, "END 32, PAD 33"));
  EXPECT_TRUE(has(c.out, "branch hand   modality hand, blocks 1, head [33,32]"));
  EXPECT_TRUE(has(c.out, "feature_dim 260 (T2MX layout v1): root[0+4] positions[4+63]"));
  EXPECT_TRUE(has(c.out, "dilations [9,3,1], padding SYMMETRIC"));
  // A tensor row: name, dtype, shape, bytes.
  EXPECT_TRUE(has(c.out, "gpt.branches[2].head.weight"));
  EXPECT_TRUE(has(c.out, "int8   [33,32]              1536  packed"));
  EXPECT_TRUE(has(c.out, "text_encoder.positional_embedding"));
  EXPECT_TRUE(has(c.out, "fp16   [77,32]"));
  EXPECT_TRUE(has(c.out, "totals per module"));
  EXPECT_TRUE(has(c.out, "totals per dtype"));
  std::remove(path.c_str());
}

TEST(InspectReport, JsonHasTheSameFactsForPrograms) {
  const std::string path = write_tiny("inspect_json.t2mx");
  const Captured c = inspect(path, ReportFormat::kJson);
  EXPECT_EQ(c.status, 0);
  EXPECT_EQ(c.out.front(), '{');
  EXPECT_TRUE(has(c.out, "\"version\":{\"major\":2,\"minor\":0}"));
  EXPECT_TRUE(has(c.out, "\"random_weights\":true"));
  EXPECT_TRUE(has(c.out,
                  "{\"name\":\"gpt.branches[2].head.weight\",\"module\":\"gpt\","
                  "\"dtype\":\"int8\",\"shape\":[33,32],\"bytes\":1536,"
                  "\"layout\":\"INT8_GEMM_16X4\"}"));
  EXPECT_TRUE(has(c.out, "\"totals_per_dtype\":{"));
  // Balanced braces and brackets (no string in this model contains any).
  int depth = 0;
  for (char ch : c.out) {
    if (ch == '{' || ch == '[') ++depth;
    if (ch == '}' || ch == ']') --depth;
    ASSERT_GE(depth, 0);
  }
  EXPECT_EQ(depth, 0);
  // A real JSON parser reads it, and the totals add up: every tensor row, the per-module and
  // the per-dtype totals each sum to the total.
  const std::string json_path = test_support::scratch_path("inspect_report.json");
  std::FILE* f = std::fopen(json_path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs(c.out.c_str(), f);
  std::fclose(f);
  const exporter::testing::CommandResult parsed = exporter::testing::run_debian_python(
      "import json\n"
      "r = json.load(open('" +
      json_path +
      "'))\n"
      "total = r['total']\n"
      "assert total['tensors'] > 0 and total['bytes'] > 0, total\n"
      "assert len(r['tensors']) == total['tensors'], (len(r['tensors']), total)\n"
      "assert sum(t['bytes'] for t in r['tensors']) == total['bytes'], total\n"
      "for key in ('totals_per_module', 'totals_per_dtype'):\n"
      "    parts = r[key].values()\n"
      "    assert sum(p['tensors'] for p in parts) == total['tensors'], (key, r[key], total)\n"
      "    assert sum(p['bytes'] for p in parts) == total['bytes'], (key, r[key], total)\n"
      "assert set(r['totals_per_dtype']) <= {'int8', 'int32', 'fp16', 'fp32'}, "
      "r['totals_per_dtype']\n"
      "assert 'gpt' in r['totals_per_module'], r['totals_per_module']\n"
      "print('totals ok', total['tensors'], total['bytes'])\n");
  EXPECT_EQ(parsed.exit_code, 0) << parsed.output;
  EXPECT_NE(parsed.output.find("totals ok"), std::string::npos) << parsed.output;
  std::remove(json_path.c_str());
  std::remove(path.c_str());
}

TEST(InspectReport, BadFileGivesOneErrorLineAndStatusOne) {
  const std::string path = test_support::scratch_path("inspect_bad.t2mx");
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs("this is not a model file at all", f);
  std::fclose(f);
  const Captured c = inspect(path, ReportFormat::kText);
  EXPECT_EQ(c.status, 1);
  EXPECT_TRUE(c.out.empty());
  EXPECT_TRUE(has(
      c.err, "t2mx inspect: invalid_file: " + path + ": file identifier: ' is ', expected 'T2MX'"))
      << c.err;
  const Captured json = inspect(path, ReportFormat::kJson);
  EXPECT_EQ(json.status, 1);
  EXPECT_TRUE(has(json.out, "\"error\":{\"code\":\"invalid_file\""));
  const Captured missing = inspect(path + ".missing", ReportFormat::kText);
  EXPECT_EQ(missing.status, 1);
  EXPECT_TRUE(has(missing.err, "not_found"));
  std::remove(path.c_str());
}

// Found by adversarial testing: a float weight of NaN (a tensor kept float) passed
// `t2mx inspect` as a valid model.
TEST(InspectReport, NonFiniteWeightIsABadFileNamingTheTensor) {
  auto model = model::testing::tiny_model(4);
  std::vector<float> weight(32 * 32, 0.01f);
  weight[70] = std::numeric_limits<float>::infinity();
  *model->gpt->base_blocks[1]->attn->value->weight = converter::float_tensor(weight, {32, 32});
  model->gpt->base_blocks[1]->attn->value->input_quant->kind = fb::ActivationQuantKind::FLOAT;
  model->gpt->base_blocks[1]->attn->value->bias->dtype = fb::DType::FP32;
  const std::string path = test_support::scratch_path("inf_weight.t2mx");
  ASSERT_TRUE(converter::write_model_file(path, *model).is_ok());
  const Captured c = inspect(path, ReportFormat::kText);
  EXPECT_EQ(c.status, 1);
  EXPECT_TRUE(has(c.err,
                  "gpt.base_blocks[1].attn.value.weight.data: element 70 is inf, expected "
                  "finite"))
      << c.err;
}

// Found by adversarial testing: `inspect --json` wrote file names byte for byte, so a name
// that is not UTF-8 (or holds a control byte) made the output invalid JSON.
TEST(InspectReport, JsonStaysValidForUnusualFileNames) {
  const std::string folder = test_support::scratch_folder("odd names");
  const std::string name = folder + "/a \"quoted\" \\ name\x01 \xff \xc3\x28 \xe2\x82.t2mx";
  ASSERT_TRUE(converter::write_model_file(name, *model::testing::tiny_model(4)).is_ok());
  const Captured good = inspect(name, ReportFormat::kJson);
  EXPECT_EQ(good.status, 0);
  const Captured missing = inspect(name + "\xfe.missing", ReportFormat::kJson);
  EXPECT_EQ(missing.status, 1);
  const std::string checks[][2] = {{good.out, "ok.json"}, {missing.out, "missing.json"}};
  for (const auto& [json, file] : checks) {
    const std::string json_path = test_support::scratch_path(file);
    std::FILE* f = std::fopen(json_path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::fputs(json.c_str(), f);
    std::fclose(f);
    const exporter::testing::CommandResult parsed = exporter::testing::run_debian_python(
        "import json\n"
        "r = json.load(open('" +
        json_path +
        "', encoding='utf-8', errors='strict'))\n"
        "p = r['path']\n"
        "assert '\"quoted\" \\\\ name\\x01 \\ufffd \\ufffd( \\ufffd' in p, repr(p)\n"
        "print('valid', repr(p[-12:]))\n");
    EXPECT_EQ(parsed.exit_code, 0) << parsed.output << json.substr(0, 300);
    EXPECT_NE(parsed.output.find("valid"), std::string::npos) << parsed.output;
  }
}

}  // namespace
}  // namespace t2mx::tools
