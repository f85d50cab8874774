// The device GPT and VQ decoders compute what the trained LibTorch models compute: a tiny run
// trained in the test, converted --fp32, teacher-forced on LibTorch's own greedy tokens, gives
// logits within 1e-4 of LibTorch's at every position (and the same argmax wherever the top two
// differ by more than 1e-4); the int8 file's token agreement is reported. Every modality's
// streaming decoder releases LibTorch's decode within 1e-4, for the symmetric decoders of that
// run and the causal ones of a second. T2M-GPT's single-branch layout (plain token table, CLIP
// text tower from TorchScript) runs and matches too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <torch/script.h>
#include <torch/torch.h>

#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "converter/torch_import/run_reader.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/text/clip_vocabulary_file.h"
#include "runtime/vq/streaming_decoder.h"
#include "tests/export/host_programs.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"
#include "training/models/gpt.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/checkpoint.h"

namespace t2mx::gpt {
namespace {

constexpr const char* kSentence = "a person walks forward and waves the right hand";

std::vector<std::uint8_t> converted(const std::string& run, bool fp32,
                                    const std::string& clip = "") {
  converter::RunReadOptions read;
  read.run_dir = run;
  read.clip_path = clip;
  auto source = converter::read_run(read);
  EXPECT_TRUE(source.ok()) << source.status().message();
  converter::WriteOptions write;
  write.fp32 = fp32;
  auto built = converter::build_model_file(*source, write);
  EXPECT_TRUE(built.ok()) << built.status().message();
  return converter::serialize_model(*built->model);
}

text::ClipContext tokenize(const char* text) {
  auto tokenizer = text::load_clip_tokenizer(T2MX_CLIP_MERGES_FOR_TEST);
  EXPECT_TRUE(tokenizer.ok());
  text::ClipContext context;
  EXPECT_TRUE(tokenizer->encode_context(text, &context).is_ok());
  return context;
}

// LibTorch's logits of every branch at the last position for `tokens` after the condition.
std::vector<torch::Tensor> torch_logits(models::MultiIndexGpt& gpt, const torch::Tensor& condition,
                                        const std::vector<std::int64_t>& tokens) {
  torch::NoGradGuard no_grad;
  const torch::Tensor input = torch::tensor(tokens, torch::kLong).view({1, -1});
  models::GptLogits out = gpt->forward(condition, input);
  std::vector<torch::Tensor> last;
  for (const torch::Tensor& t : {out.body, out.hand, out.face}) {
    if (t.defined()) last.push_back(t[0][-1].contiguous());
  }
  return last;
}

struct Agreement {
  int positions = 0, argmax_equal = 0;
  double max_abs_diff = 0.0;
};

// Runs the runtime teacher-forced on `tokens` and compares each position with LibTorch.
Agreement compare(const GptModel& model, models::MultiIndexGpt& gpt, const torch::Tensor& condition,
                  const std::vector<std::int64_t>& tokens, const char* text, double tolerance) {
  auto session = GptSession::create(model, nullptr);
  EXPECT_TRUE(session.ok());
  EXPECT_TRUE(session->begin(text, nullptr).is_ok());
  Agreement a;
  for (std::size_t t = 0; t <= tokens.size(); ++t) {
    StepLogits logits;
    const int input = t == 0 ? -1 : static_cast<int>(tokens[t - 1]);
    EXPECT_TRUE(session->step(input, &logits).is_ok());
    const std::vector<std::int64_t> prefix(tokens.begin(), tokens.begin() + static_cast<long>(t));
    const std::vector<torch::Tensor> want = torch_logits(gpt, condition, prefix);
    EXPECT_EQ(static_cast<int>(want.size()), logits.branches);
    for (int b = 0; b < logits.branches; ++b) {
      const float* w = want[static_cast<std::size_t>(b)].data_ptr<float>();
      int best_runtime = 0, best_torch = 0;
      float first = -INFINITY, second = -INFINITY;
      for (int i = 0; i < logits.count; ++i) {
        const double d = std::fabs(logits.branch[b][i] - w[i]);
        a.max_abs_diff = std::max(a.max_abs_diff, d);
        if (tolerance > 0.0) {
          EXPECT_LE(d, tolerance) << "position " << t << " branch " << b << " logit " << i;
        }
        if (logits.branch[b][i] > logits.branch[b][best_runtime]) best_runtime = i;
        if (w[i] > w[best_torch]) best_torch = i;
        if (w[i] > first) {
          second = first;
          first = w[i];
        } else if (w[i] > second) {
          second = w[i];
        }
      }
      ++a.positions;
      a.argmax_equal += best_runtime == best_torch;
      if (tolerance > 0.0 && first - second > 1e-4) {
        EXPECT_EQ(best_runtime, best_torch) << "position " << t << " branch " << b;
      }
    }
  }
  return a;
}

class GptEquivalenceTest : public train::TrainedTinyRunTest<3, 1> {
 public:
  static void SetUpTestSuite() {
    TrainedTinyRunTest::SetUpTestSuite();
    run_ = &run_path();
    // The same with causal decoders (right padding 1 frame at each layer's rate).
    models::ModelConfig causal = train::tiny_config();
    for (models::Modality m :
         {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
      causal.vq(m).padding = models::ConvPadding::kCausal;
      causal.vq(m).causal_right_pad = 1;
    }
    const std::string causal_config = run_dir("causal_config.txt");
    std::ofstream(causal_config) << models::config_to_text(causal);
    causal_run_ = new std::string(run_dir("causal_run"));
    train::StageRunOptions options = tiny_run_options(*causal_run_, 2, 2);
    options.config = causal_config;
    const Status causal_trained = train::run_all(options);
    ASSERT_TRUE(causal_trained.is_ok()) << causal_trained.message();
  }
  static void TearDownTestSuite() {
    delete causal_run_;
    TrainedTinyRunTest::TearDownTestSuite();
  }
  static inline const std::string* run_ = nullptr;
  static inline std::string* causal_run_ = nullptr;
};

void collect_frames(void* context, const float* frames, int count);
struct Released {
  std::vector<float> values;
  int dim = 0;
};
void collect_frames(void* context, const float* frames, int count) {
  auto* r = static_cast<Released*>(context);
  r->values.insert(r->values.end(), frames, frames + static_cast<std::size_t>(count) * r->dim);
}

// Every modality of `run` converted --fp32: the streaming decoder's released frames against
// LibTorch's decode of the same tokens (odd count, every code id reachable). Returns the
// largest difference seen.
double expect_decoders_match_libtorch(const std::string& run) {
  const std::vector<std::uint8_t> bytes = converted(run, true);
  testing::LoadedModel fp32(bytes);
  EXPECT_TRUE(fp32.ok()) << fp32.error();
  if (!fp32.ok()) return INFINITY;
  double worst = 0.0;
  for (models::Modality m :
       {models::Modality::kBody, models::Modality::kHand, models::Modality::kFace}) {
    const std::string name = models::modality_name(m);
    auto meta = train::read_checkpoint_meta(run + "/vq_" + name + ".ckpt");
    EXPECT_TRUE(meta.ok()) << name;
    if (!meta.ok()) continue;
    const models::ModelConfig config = models::config_from_text(meta->config_text).value();
    models::VqVae vq(config.vq(m));
    train::CheckpointParts parts;
    parts.modules = {{"vq_" + name, vq.ptr().get()}};
    parts.torch_cpu_generator = false;
    EXPECT_TRUE(train::load_checkpoint(run + "/vq_" + name + ".ckpt", parts, "vq_" + name).ok());
    vq->eval();

    const fb::ModalityKind kind = m == models::Modality::kBody   ? fb::ModalityKind::BODY
                                  : m == models::Modality::kHand ? fb::ModalityKind::HAND
                                                                 : fb::ModalityKind::FACE;
    auto decoder = vq::DecoderModel::prepare(*fp32.model().modality(kind));
    EXPECT_TRUE(decoder.ok()) << name << ": " << decoder.status().message();
    if (!decoder.ok()) continue;
    const int codes = config.vq(m).codebook_size;
    std::vector<std::int64_t> tokens;
    for (int i = 0; i < 11; ++i) tokens.push_back((i * 7 + 3) % codes);

    std::vector<std::uint8_t> state(vq::StreamingDecoder::state_bytes(*decoder) + 64);
    void* aligned = state.data() + (64 - reinterpret_cast<std::uintptr_t>(state.data()) % 64) % 64;
    auto stream = vq::StreamingDecoder::create(*decoder, aligned, state.size() - 64);
    EXPECT_TRUE(stream.ok()) << stream.status().message();
    if (!stream.ok()) continue;
    Released released;
    released.dim = decoder->feature_dim();
    for (std::int64_t t : tokens) {
      EXPECT_TRUE(stream->push(static_cast<int>(t), collect_frames, &released).is_ok());
    }
    EXPECT_TRUE(stream->finish(collect_frames, &released).is_ok());

    torch::NoGradGuard no_grad;
    const torch::Tensor want =
        vq->decode(torch::tensor(tokens, torch::kLong).view({1, -1}))[0].contiguous();
    EXPECT_EQ(static_cast<std::int64_t>(released.values.size()), want.numel()) << name;
    if (static_cast<std::int64_t>(released.values.size()) != want.numel()) continue;
    const float* w = want.data_ptr<float>();
    double max_diff = 0.0;
    for (std::size_t i = 0; i < released.values.size(); ++i) {
      max_diff = std::max(max_diff, static_cast<double>(std::fabs(released.values[i] - w[i])));
    }
    EXPECT_LE(max_diff, 1e-4) << name << " decoder of " << run;
    worst = std::max(worst, max_diff);
  }
  return worst;
}

TEST_F(GptEquivalenceTest, Fp32SymmetricDecodersStreamLibTorchsDecode) {
  std::printf("symmetric decoders: max |fp32 file - LibTorch| = %.3g\n",
              expect_decoders_match_libtorch(*run_));
}

TEST_F(GptEquivalenceTest, Fp32CausalDecodersStreamLibTorchsDecode) {
  std::printf("causal decoders: max |fp32 file - LibTorch| = %.3g\n",
              expect_decoders_match_libtorch(*causal_run_));
}

TEST_F(GptEquivalenceTest, Fp32FileMatchesLibTorchTeacherForcedAndInt8AgreementIsReported) {
  auto meta = train::read_checkpoint_meta(*run_ + "/gpt.ckpt");
  ASSERT_TRUE(meta.ok());
  const models::ModelConfig config = models::config_from_text(meta->config_text).value();
  models::MultiIndexGpt gpt(config.gpt);
  models::ClipTextEncoder text(config.text);
  train::CheckpointParts parts;
  parts.modules = {{"gpt", gpt.ptr().get()}, {"text", text.ptr().get()}};
  parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::load_checkpoint(*run_ + "/gpt.ckpt", parts).ok());
  gpt->eval();
  text->eval();
  torch::NoGradGuard no_grad;
  const models::ClipBatch batch = models::clip_batch({tokenize(kSentence)});
  const torch::Tensor condition = text->forward(batch.ids, batch.eot_index);

  // LibTorch's greedy body tokens (the teacher forcing), at most 12.
  std::vector<std::int64_t> tokens;
  for (int t = 0; t < 12; ++t) {
    const torch::Tensor body = torch_logits(gpt, condition, tokens)[0];
    const std::int64_t next = body.argmax().item<std::int64_t>();
    if (next >= config.gpt.codebook_size) break;
    tokens.push_back(next);
  }
  ASSERT_FALSE(tokens.empty());

  testing::LoadedModel fp32(converted(*run_, true));
  ASSERT_TRUE(fp32.ok()) << fp32.error();
  // The runtime's condition is the text encoder's.
  {
    auto session = GptSession::create(fp32.gpt(), nullptr);
    ASSERT_TRUE(session.ok());
    ASSERT_TRUE(session->begin(kSentence, nullptr).is_ok());
    const float* want = condition.contiguous().data_ptr<float>();
    for (int i = 0; i < config.text.output_dim; ++i) {
      EXPECT_NEAR(session->condition()[i], want[i], 1e-5) << "condition " << i;
    }
  }
  const Agreement exact = compare(fp32.gpt(), gpt, condition, tokens, kSentence, 1e-4);
  EXPECT_EQ(exact.argmax_equal, exact.positions);

  testing::LoadedModel int8(converted(*run_, false));
  ASSERT_TRUE(int8.ok()) << int8.error();
  const Agreement q = compare(int8.gpt(), gpt, condition, tokens, kSentence, 0.0);
  // Reported, not bounded here (the issue "int8 accuracy" sets the bound).
  std::printf(
      "int8 vs LibTorch, teacher-forced: greedy agreement %d/%d, max |logit diff| %.4g "
      "(fp32 file: %.3g)\n",
      q.argmax_equal, q.positions, q.max_abs_diff, exact.max_abs_diff);
  RecordProperty("int8_greedy_agreement",
                 std::to_string(q.argmax_equal) + "/" + std::to_string(q.positions));
}

// T2M-GPT as released: one body branch, the plain token table, HumanML3D features; the text
// condition from a CLIP text tower exported to TorchScript.
TEST(GptEquivalence, T2mGptLayoutMatchesLibTorch) {
  const std::string dir = test_support::scratch_folder("t2mgpt");
  const char* source = std::getenv("T2MX_SOURCE_DIR");
  if (source == nullptr) source = T2MX_TEST_SOURCE_DIR;
  using exporter::testing::run_host_command;
  const auto fixtures =
      run_host_command(std::string("/usr/bin/python3 ") + source +
                       "/tests/import_t2mgpt/make_t2mgpt_fixtures.py " + dir + " --converter");
  ASSERT_EQ(fixtures.exit_code, 0) << fixtures.output;
  const auto imported =
      run_host_command(std::string(T2MX_TRAIN_EXE) + " import-t2mgpt --vq " + dir +
                       "/vq_small.pth --gpt " + dir + "/gpt_small.pth --mean " + dir +
                       "/Mean.npy --std " + dir + "/Std.npy --heads 4 -o " + dir + "/run");
  ASSERT_EQ(imported.exit_code, 0) << imported.output;

  testing::LoadedModel fp32(converted(dir + "/run", true, dir + "/clip_text.pt"));
  ASSERT_TRUE(fp32.ok()) << fp32.error();
  EXPECT_EQ(fp32.gpt().branches().size(), 1u);

  auto meta = train::read_checkpoint_meta(dir + "/run/gpt.ckpt");
  const models::ModelConfig config = models::config_from_text(meta->config_text).value();
  models::MultiIndexGpt gpt(config.gpt);
  train::CheckpointParts parts;
  parts.modules = {{"gpt", gpt.ptr().get()}};
  parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::load_checkpoint(dir + "/run/gpt.ckpt", parts).ok());
  gpt->eval();
  torch::jit::Module clip = torch::jit::load(dir + "/clip_text.pt");
  const text::ClipContext context = tokenize(kSentence);
  std::vector<std::int64_t> ids(context.ids, context.ids + text::kClipContextLength);
  torch::NoGradGuard no_grad;
  const torch::Tensor condition =
      clip.forward({torch::tensor(ids, torch::kLong).view({1, -1})}).toTensor();
  const std::vector<std::int64_t> tokens = {3, 17, 63, 0, 42};
  const Agreement a = compare(fp32.gpt(), gpt, condition, tokens, kSentence, 1e-4);
  EXPECT_EQ(a.argmax_equal, a.positions);
}

}  // namespace
}  // namespace t2mx::gpt
