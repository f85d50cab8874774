// `t2mx-convert model` on runs the tests train themselves (a few steps of the tiny config on a
// tiny synthetic set) and on T2M-GPT checkpoints written by Debian's python3-torch: the files
// load in the runtime, hold the checkpoints' values (exactly in fp32, within half a step in
// int8), do not depend on the thread count, and broken runs are named with nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <torch/script.h>
#include <torch/torch.h>

#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/model/model.h"
#include "runtime/model/tensor_view.h"
#include "tests/export/host_programs.h"
#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"
#include "training/models/gpt.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/checkpoint.h"
#include "training/train/feature_normalizer.h"

namespace t2mx::converter {
namespace {

namespace fs = std::filesystem;
using exporter::testing::CommandResult;
using exporter::testing::run_host_command;

CommandResult convert(const std::string& args) {
  return run_host_command(std::string(T2MX_CONVERT_PROGRAM) + " model " + args);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The modules of a run, loaded with LibTorch from its checkpoints (the reference the file is
// compared with).
struct RunModules {
  models::ModelConfig config;
  models::VqVae body{nullptr};
  train::FeatureNormalizer body_norm{nullptr};
  models::MultiIndexGpt gpt{nullptr};
  models::ClipTextEncoder text{nullptr};
};

RunModules load_run(const std::string& run) {
  RunModules m;
  auto meta = train::read_checkpoint_meta(run + "/gpt.ckpt");
  EXPECT_TRUE(meta.ok());
  m.config = models::config_from_text(meta->config_text).value();
  m.body = models::VqVae(m.config.body);
  m.body_norm = train::FeatureNormalizer(m.config.body.input_dim);
  m.gpt = models::MultiIndexGpt(m.config.gpt);
  m.text = models::ClipTextEncoder(m.config.text);
  train::CheckpointParts vq;
  vq.modules = {{"vq_body", m.body.ptr().get()}, {"norm_body", m.body_norm.ptr().get()}};
  vq.torch_cpu_generator = false;
  EXPECT_TRUE(train::load_checkpoint(run + "/vq_body.ckpt", vq).ok());
  train::CheckpointParts gpt;
  gpt.modules = {{"gpt", m.gpt.ptr().get()}, {"text", m.text.ptr().get()}};
  gpt.torch_cpu_generator = false;
  EXPECT_TRUE(train::load_checkpoint(run + "/gpt.ckpt", gpt).ok());
  return m;
}

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat).contiguous();
  return std::vector<float>(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
}

// A float tensor of the file, row-major.
std::vector<float> file_floats(const fb::Tensor* tensor) {
  const model::TensorView v = model::view_of(tensor);
  EXPECT_EQ(v.dtype, fb::DType::FP32);
  return std::vector<float>(v.as<float>(), v.as<float>() + v.elements());
}

// Element `index` (row-major in the tensor's shape) of an int8 tensor of the file, dequantized.
float file_int8_value(const fb::Tensor* tensor, std::size_t index) {
  const model::TensorView v = model::view_of(tensor);
  std::size_t inner = 1;
  for (std::uint32_t i = 1; i < v.rank; ++i) inner *= v.shape[i];
  const std::size_t row = index / inner;
  std::size_t at = index;
  if (v.layout == fb::TensorLayout::INT8_GEMM_16X4) {
    kernels::FileWeightLayout l;
    l.out_channels = static_cast<int>(v.shape[0]);
    l.in_channels = static_cast<int>(v.shape[1]);
    l.taps = v.rank == 3 ? static_cast<int>(v.shape[2]) : 1;
    const std::size_t taps = static_cast<std::size_t>(l.taps);
    at = l.offset(static_cast<int>(row), static_cast<int>(index % inner / taps),
                  static_cast<int>(index % inner % taps));
  }
  return static_cast<float>(v.as<std::int8_t>()[at]) * v.scales[row];
}

class ConvertRunTest : public train::TrainedTinyRunTest<2, 1> {
 protected:
  const std::string* run_ = &run_path();
};

TEST_F(ConvertRunTest, Fp32FileHoldsTheCheckpointsValuesExactly) {
  const std::string out = test_support::scratch_path("fp32.t2mx");
  const CommandResult run = convert("--run " + *run_ + " -o " + out + " --fp32");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto loaded = model::Model::load(out.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  RunModules m = load_run(*run_);
  const fb::Model& f = loaded->file();
  EXPECT_EQ(f.max_tokens(), static_cast<std::uint32_t>(m.config.gpt.block_size - 1));
  EXPECT_NE(f.canonical_rest_joints(), nullptr);

  // The body expert: decoder, codebook, the statistics saved with it.
  const fb::Modality* body = loaded->modality(fb::ModalityKind::BODY);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(file_floats(body->decoder()->conv_in()->weight()),
            values_of(m.body->decoder->model->named_parameters()["0.weight"]));
  EXPECT_EQ(file_floats(body->decoder()->conv_out()->bias()),
            values_of(m.body->decoder->model->named_parameters()["6.bias"]));
  EXPECT_EQ(file_floats(body->codebook()), values_of(m.body->quantizer->codebook));
  EXPECT_EQ(file_floats(body->mean()), values_of(m.body_norm->mean));
  EXPECT_EQ(file_floats(body->std()), values_of(m.body_norm->stddev));

  // The GPT: a base block, a branch head; the folded input table.
  const fb::Gpt& g = loaded->gpt();
  EXPECT_EQ(file_floats(g.base_blocks()->Get(0)->attn()->out()->weight()),
            values_of(m.gpt->trans_base->blocks->named_parameters()["0.attn.proj.weight"]));
  EXPECT_EQ(file_floats(loaded->branch("hand")->head()->weight()),
            values_of(m.gpt->trans_head_hand->head->weight));
  const torch::Tensor table =
      torch::cat({m.gpt->trans_base->code_proj(m.gpt->trans_base->body_codebook),
                  m.gpt->trans_base->special_emb},
                 0);
  const std::vector<float> folded = file_floats(g.token_embedding());
  const std::vector<float> expected = values_of(table);
  ASSERT_EQ(folded.size(), expected.size());
  for (std::size_t i = 0; i < folded.size(); ++i) ASSERT_NEAR(folded[i], expected[i], 1e-5) << i;

  // The text encoder trained with the GPT: CLIP's fused q/k/v split, the projection transposed.
  const fb::TextEncoder& t = loaded->text_encoder();
  const auto& block = *m.text->transformer->resblocks[0]->as<models::ClipResidualBlockImpl>();
  const int w = m.config.text.width;
  EXPECT_EQ(file_floats(t.blocks()->Get(0)->attn()->key()->weight()),
            values_of(block.attn->in_proj_weight.slice(0, w, 2 * w)));
  EXPECT_EQ(file_floats(t.text_projection()->weight()), values_of(m.text->text_projection.t()));
  EXPECT_EQ(file_floats(t.token_embedding()), values_of(m.text->token_embedding->weight));
  EXPECT_EQ(t.tokenizer()->merges()->size(), 48894u);
}

// A GPT trained over another run's experts and text encoder (t2mx-train gpt --experts-from): the
// encoder stayed frozen (text.trainable=0 in the run's config) but is the trained one, in the run.
TEST_F(ConvertRunTest, AGptOverAnotherRunsFrozenTextEncoderConvertsWithThatEncoder) {
  train::StageRunOptions gpt;
  gpt.data = data_path();
  gpt.config = config_path();
  gpt.out = test_support::scratch_folder("experts_from");
  gpt.experts_from = *run_;
  gpt.steps = 2;
  gpt.threads = 1;
  gpt.progress = train::TrainingProgress::Mode::kQuiet;
  ASSERT_TRUE(train::run_gpt(gpt).is_ok());
  RunModules m = load_run(gpt.out);
  ASSERT_FALSE(m.config.text.trainable);
  const std::string out = test_support::scratch_path("experts_from.t2mx");
  const CommandResult run = convert("--run " + gpt.out + " -o " + out + " --fp32");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto loaded = model::Model::load(out.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(file_floats(loaded->text_encoder().token_embedding()),
            values_of(m.text->token_embedding->weight));
  // It names that encoder, and CLIP is refused for it.
  const CommandResult clip = convert("--run " + gpt.out + " -o " + out + " --clip x.pt");
  EXPECT_EQ(clip.exit_code, 2) << clip.output;
  EXPECT_NE(clip.output.find("text.ckpt in the run"), std::string::npos) << clip.output;
}

TEST_F(ConvertRunTest, Int8FileIsWithinHalfAQuantizationStepOfTheCheckpoint) {
  const std::string out = test_support::scratch_path("int8.t2mx");
  const CommandResult run = convert("--run " + *run_ + " -o " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto loaded = model::Model::load(out.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  RunModules m = load_run(*run_);
  const fb::Modality* body = loaded->modality(fb::ModalityKind::BODY);
  const auto& res = *m.body->decoder->model[2]->as<models::SequentialStageImpl>();
  const std::pair<const fb::Tensor*, torch::Tensor> pairs[] = {
      {loaded->gpt().base_blocks()->Get(0)->mlp()->fc()->weight(),
       m.gpt->trans_base->blocks->named_parameters()["0.mlp.0.weight"]},
      {loaded->branch("face")->head()->weight(), m.gpt->trans_head_face->head->weight},
      {body->decoder()->stages()->Get(0)->res_blocks()->Get(0)->conv1()->weight(),
       res.named_parameters()["0.model.0.conv1.weight"]},
      {loaded->text_encoder().token_embedding(), m.text->token_embedding->weight}};
  for (const auto& [tensor, reference] : pairs) {
    const model::TensorView v = model::view_of(tensor);
    ASSERT_EQ(v.dtype, fb::DType::INT8);
    const std::vector<float> want = values_of(reference);
    ASSERT_EQ(want.size(), v.elements());
    std::size_t inner = want.size() / v.shape[0];
    for (std::size_t i = 0; i < want.size(); ++i) {
      const float step = v.scales[i / inner];
      ASSERT_LE(std::fabs(file_int8_value(tensor, i) - want[i]), 0.5f * step * (1 + 1e-5f))
          << "element " << i << " of a [" << v.shape[0] << ", ...] tensor";
    }
  }
}

TEST_F(ConvertRunTest, TheFileDoesNotDependOnTheThreadCount) {
  const std::string one = test_support::scratch_path("one.t2mx");
  const std::string two = test_support::scratch_path("two.t2mx");
  ASSERT_EQ(convert("--run " + *run_ + " -o " + one + " --threads 1").exit_code, 0);
  ASSERT_EQ(convert("--run " + *run_ + " -o " + two + " --threads 2").exit_code, 0);
  const std::string a = read_bytes(one), b = read_bytes(two);
  EXPECT_GT(a.size(), 0u);
  EXPECT_TRUE(a == b) << "files differ (" << a.size() << " and " << b.size() << " bytes)";
}

TEST_F(ConvertRunTest, KeepFloatKeepsTheMatchingLayersAndRefusesAPatternThatMatchesNone) {
  const std::string out = test_support::scratch_path("kept.t2mx");
  CommandResult run =
      convert("--run " + *run_ + " -o " + out + " --keep-float 'gpt.branches.*.head'" +
              " --keep-float 'modalities.face.decoder.conv_out=fp16'");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto loaded = model::Model::load(out.c_str());
  ASSERT_TRUE(loaded.ok());
  for (const char* branch : {"body", "hand", "face"})
    EXPECT_EQ(loaded->branch(branch)->head()->weight()->dtype(), fb::DType::FP32) << branch;
  EXPECT_EQ(loaded->gpt().base_blocks()->Get(0)->mlp()->fc()->weight()->dtype(), fb::DType::INT8);
  EXPECT_EQ(loaded->modality(fb::ModalityKind::FACE)->decoder()->conv_out()->weight()->dtype(),
            fb::DType::FP16);
  run = convert("--run " + *run_ + " -o " + out + " --keep-float 'gpt.branch.head'");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("--keep-float 'gpt.branch.head' matches no layer"), std::string::npos)
      << run.output;
  EXPECT_EQ(convert("--run " + *run_ + " -o " + out + " --keep-float 'x=fp8'").exit_code, 2);
}

// One broken copy of the run per case: the named error, exit 1, and the output path as it was.
struct BrokenRun {
  const char* name;
  std::function<void(const std::string& run)> damage;
  const char* message;
};

void resave_gpt(const std::string& run, const std::function<void(RunModules&)>& edit,
                bool keep_text = true) {
  RunModules m = load_run(run);
  edit(m);
  auto meta = train::read_checkpoint_meta(run + "/gpt.ckpt");
  train::CheckpointParts parts;
  parts.modules = {{"gpt", m.gpt.ptr().get()}};
  if (keep_text) parts.modules.emplace_back("text", m.text.ptr().get());
  parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::save_checkpoint(run + "/gpt.ckpt", *meta, parts).is_ok());
}

void resave_vq_body(const std::string& run, const std::function<void(RunModules&)>& edit,
                    const std::string& config_text = "") {
  RunModules m = load_run(run);
  edit(m);
  auto meta = train::read_checkpoint_meta(run + "/vq_body.ckpt");
  if (!config_text.empty()) meta->config_text = config_text;
  train::CheckpointParts parts;
  parts.modules = {{"vq_body", m.body.ptr().get()}, {"norm_body", m.body_norm.ptr().get()}};
  parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::save_checkpoint(run + "/vq_body.ckpt", *meta, parts).is_ok());
}

TEST_F(ConvertRunTest, BrokenRunsAreNamedAndNothingIsWritten) {
  const BrokenRun cases[] = {
      {"missing expert", [](const std::string& run) { fs::remove(run + "/vq_hand.ckpt"); },
       "vq_hand.ckpt is missing (written by t2mx-train vq --modality hand)"},
      {"NaN weight",
       [](const std::string& run) {
         resave_gpt(run, [](RunModules& m) {
           torch::NoGradGuard no_grad;
           m.gpt->trans_head->head->weight.view(-1)[5] = NAN;
         });
       },
       "gpt.ckpt: tensor 'trans_head.head.weight' value 5 is NaN"},
      {"expert retrained after the GPT",
       [](const std::string& run) {
         resave_vq_body(run, [](RunModules& m) {
           torch::NoGradGuard no_grad;
           m.body->quantizer->codebook.view(-1)[0] += 0.5f;
         });
       },
       "is not the body expert's"},
      {"configs disagree",
       [](const std::string& run) {
         const models::ModelConfig gpt_config = load_run(run).config;
         models::ModelConfig other = gpt_config;
         other.body.causal_right_pad = 2;
         other.body.padding = models::ConvPadding::kCausal;
         resave_vq_body(
             run, [](RunModules&) {}, models::config_to_text(other));
       },
       "the body expert's config"},
      {"text encoder missing from gpt.ckpt",
       [](const std::string& run) {
         resave_gpt(
             run, [](RunModules&) {}, false);
       },
       "text"},
  };
  for (const BrokenRun& c : cases) {
    std::string name = c.name;
    for (char& ch : name) ch = ch == ' ' ? '_' : ch;
    const std::string folder = test_support::scratch_folder("broken_" + name);
    const std::string run = folder + "/run";
    fs::copy(*run_, run, fs::copy_options::recursive);
    c.damage(run);
    const std::string out = folder + "/model.t2mx";
    { std::ofstream(out) << "the old file"; }
    const CommandResult result = convert("--run " + run + " -o " + out);
    EXPECT_EQ(result.exit_code, 1) << c.name << ": " << result.output;
    EXPECT_NE(result.output.find(c.message), std::string::npos) << c.name << ": " << result.output;
    EXPECT_EQ(read_bytes(out), "the old file") << c.name;
    int entries = 0;
    for (const auto& e : fs::directory_iterator(folder)) entries += e.path().filename() != "run";
    EXPECT_EQ(entries, 1) << c.name << ": a temporary was left behind";
  }
}

TEST(ConvertModelCommand, UsageAndMissingInputs) {
  EXPECT_EQ(convert("--help").exit_code, 0);
  EXPECT_EQ(convert("").exit_code, 2);
  EXPECT_EQ(convert("--run x").exit_code, 2);
  EXPECT_EQ(convert("--run x -o y --frobnicate").exit_code, 2);
  EXPECT_EQ(convert("--run x -o y --threads 0").exit_code, 2);
  const std::string missing = test_support::scratch_path("no_such_run");
  const CommandResult run = convert("--run " + missing + " -o " + missing + ".t2mx");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find(missing + ": not a folder"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(missing + ".t2mx"));
}

// T2M-GPT as released (written by python3-torch), imported, then converted with a CLIP text
// tower exported to TorchScript under OpenAI CLIP's names.
TEST(ConvertModelCommand, ImportedT2mGptConvertsWithClipAndLoads) {
  const std::string dir = test_support::scratch_folder("t2mgpt");
  const char* source = std::getenv("T2MX_SOURCE_DIR");  // set by ctest
  if (source == nullptr) source = T2MX_TEST_SOURCE_DIR;
  const CommandResult fixtures =
      run_host_command(std::string("/usr/bin/python3 ") + source +
                       "/tests/import_t2mgpt/make_t2mgpt_fixtures.py " + dir + " --converter");
  ASSERT_EQ(fixtures.exit_code, 0) << fixtures.output;
  const CommandResult imported =
      run_host_command(std::string(T2MX_TRAIN_EXE) + " import-t2mgpt --vq " + dir +
                       "/vq_small.pth --gpt " + dir + "/gpt_small.pth --mean " + dir +
                       "/Mean.npy --std " + dir + "/Std.npy --heads 4 -o " + dir + "/run");
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  const std::string out = dir + "/t2mgpt.t2mx";
  CommandResult run = convert("--run " + dir + "/run -o " + out);
  EXPECT_EQ(run.exit_code, 2) << "a frozen-CLIP run needs --clip";
  EXPECT_NE(run.output.find("give --clip"), std::string::npos) << run.output;
  run = convert("--run " + dir + "/run -o " + out + " --clip " + dir + "/clip_text.pt --fp32");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  auto loaded = model::Model::load(out.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->file().fps(), 20u);
  EXPECT_EQ(loaded->gpt().branches()->size(), 1u);
  const fb::Modality* body = loaded->modality(fb::ModalityKind::BODY);
  ASSERT_NE(body, nullptr);
  EXPECT_EQ(body->feature_layout(), fb::FeatureLayout::HUMANML3D_263);
  EXPECT_EQ(body->feature_dim(), 263u);
  EXPECT_EQ(loaded->modality(fb::ModalityKind::HAND), nullptr);
  // CLIP's values, by OpenAI's names: the fused in_proj_weight's value rows, text_projection^T.
  const fb::TextEncoder& t = loaded->text_encoder();
  EXPECT_EQ(t.width(), 64u);
  EXPECT_EQ(t.embed_dim(), 512u);
  torch::jit::Module clip = torch::jit::load(dir + "/clip_text.pt");
  std::map<std::string, torch::Tensor> p;
  for (const auto& named : clip.named_parameters(true)) p[named.name] = named.value;
  EXPECT_EQ(file_floats(t.blocks()->Get(0)->attn()->value()->weight()),
            values_of(p["transformer.resblocks.0.attn.in_proj_weight"].slice(0, 128, 192)));
  EXPECT_EQ(file_floats(t.text_projection()->weight()), values_of(p["text_projection"].t()));
  // The GPT's plain token table is T2M-GPT's tok_emb.
  EXPECT_EQ(model::view_of(loaded->gpt().token_embedding()).shape[0], 66u);
}

}  // namespace
}  // namespace t2mx::converter
