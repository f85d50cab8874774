// The streaming VQ decoders: token by token, every released frame equals the reference
// kernels' whole-sequence decode bit for bit, for symmetric and causal decoders, int8 and fp32
// files, on every CPU path; frames are released as soon as no future token can change them;
// nothing is allocated while decoding. The opt-in XNNPACK backend: its frames are the float
// decode of the dequantized weights within float rounding, its operators live in the decoder's
// memory, and neither creating nor decoding touches the heap.
#include "runtime/vq/streaming_decoder.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <optional>
#include <random>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "platform/thread_pool.h"
#include "runtime/model/model.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::vq {
namespace {

// A loaded example model with its decoder settings changed before writing.
class ExampleFile {
 public:
  // `static_convs`: every decoder convolution takes a static int8 input (scale 0.05, zero
  // point -10) instead of dynamic per-frame scales.
  ExampleFile(fb::PaddingMode mode, int lookahead, bool fp32, bool static_convs = false) {
    auto source = converter::make_example_float_model(converter::example_config("tiny"), 4);
    EXPECT_TRUE(source.ok());
    for (converter::FloatModality& m : source->modalities) {
      m.decoder.padding_mode = mode;
      m.decoder.lookahead_frames = static_cast<std::uint32_t>(lookahead);
    }
    converter::WriteOptions options;
    options.fp32 = fp32;
    if (static_convs) {
      auto plain = converter::build_model_file(*source, options);
      EXPECT_TRUE(plain.ok());
      for (const converter::WrittenLayer& l : plain->layers) {
        if (l.path.find(".decoder.") != std::string::npos)
          options.static_inputs[l.path] = {0.05f, -10};
      }
    }
    auto built = converter::build_model_file(*source, options);
    EXPECT_TRUE(built.ok()) << built.status().message();
    const std::vector<std::uint8_t> bytes = converter::serialize_model(*built->model);
    storage_.reset(
        static_cast<std::uint8_t*>(std::aligned_alloc(64, (bytes.size() + 63) / 64 * 64)));
    std::memcpy(storage_.get(), bytes.data(), bytes.size());
    auto model = model::Model::load_from_bytes(storage_.get(), bytes.size());
    EXPECT_TRUE(model.ok()) << model.status().message();
    model_.emplace(std::move(model).value());
  }
  const fb::Modality& modality(fb::ModalityKind kind) const { return *model_->modality(kind); }

 private:
  struct Free {
    void operator()(std::uint8_t* p) const { std::free(p); }
  };
  std::unique_ptr<std::uint8_t, Free> storage_;
  std::optional<model::Model> model_;
};

struct Collected {
  std::vector<float> frames;
  int feature_dim = 0;
};

void collect(void* context, const float* frames, int count) {
  auto* c = static_cast<Collected*>(context);
  c->frames.insert(c->frames.end(), frames,
                   frames + static_cast<std::size_t>(count) * c->feature_dim);
}

struct AlignedState {
  explicit AlignedState(std::size_t bytes)
      : data(static_cast<std::uint8_t*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64))),
        size(bytes) {}
  ~AlignedState() { std::free(data); }
  std::uint8_t* data;
  std::size_t size;
};

std::vector<int> random_tokens(int count, int k, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(0, k - 1);
  std::vector<int> t(static_cast<std::size_t>(count));
  for (int& x : t) x = d(rng);
  return t;
}

void expect_streaming_equals_reference(const ExampleFile& file, fb::ModalityKind kind) {
  auto model = DecoderModel::prepare(file.modality(kind));
  ASSERT_TRUE(model.ok()) << model.status().message();
  AlignedState memory(StreamingDecoder::state_bytes(*model));
  auto decoder = StreamingDecoder::create(*model, memory.data, memory.size);
  ASSERT_TRUE(decoder.ok()) << decoder.status().message();
  for (int count : {1, 2, 7, 23}) {
    const std::vector<int> tokens = random_tokens(count, model->codebook_size(), 100 + count);
    auto offline = reference_decode(*model, tokens.data(), count);
    ASSERT_TRUE(offline.ok());
    decoder->reset();
    Collected got;
    got.feature_dim = model->feature_dim();
    for (int t = 0; t < count; ++t) {
      ASSERT_TRUE(decoder->push(tokens[static_cast<std::size_t>(t)], collect, &got).is_ok());
      // A frame is out as soon as nothing later can change it.
      const int expected =
          std::max(0, (t + 1) * model->frames_per_token() - model->lookahead_frames());
      ASSERT_EQ(decoder->released_frames(), expected) << "after token " << t;
    }
    ASSERT_TRUE(decoder->finish(collect, &got).is_ok());
    ASSERT_EQ(got.frames.size(), offline->size()) << count << " tokens";
    int first_diff = -1;
    double max_diff = 0;
    for (std::size_t i = 0; i < got.frames.size(); ++i) {
      const double d = std::fabs(double(got.frames[i]) - (*offline)[i]);
      if (d > 0 && first_diff < 0) first_diff = static_cast<int>(i / model->feature_dim());
      max_diff = std::max(max_diff, d);
    }
    EXPECT_EQ(std::memcmp(got.frames.data(), offline->data(), sizeof(float) * got.frames.size()), 0)
        << count << " tokens: streamed frames differ from the whole-sequence decode; first frame "
        << first_diff << " max " << max_diff << " got " << got.frames[0] << " ref "
        << (*offline)[0];
  }
}

TEST(StreamingDecoder, SymmetricInt8FramesEqualTheWholeSequenceDecode) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  for (auto kind : {fb::ModalityKind::BODY, fb::ModalityKind::HAND, fb::ModalityKind::FACE})
    expect_streaming_equals_reference(file, kind);
}

TEST(StreamingDecoder, CausalDecodersReleaseFramesAfterTheirLookAhead) {
  for (int lookahead : {0, 1}) {
    const ExampleFile file(fb::PaddingMode::CAUSAL, lookahead, false);
    auto model = DecoderModel::prepare(file.modality(fb::ModalityKind::BODY));
    ASSERT_TRUE(model.ok());
    if (lookahead == 0) {
      EXPECT_EQ(model->lookahead_frames(), 0) << "strictly causal";
    }
    expect_streaming_equals_reference(file, fb::ModalityKind::BODY);
  }
}

TEST(StreamingDecoder, StaticInputInt8FramesEqualTheWholeSequenceDecode) {
  // Padding frames are the zero point's rows (pad()) in the stream and quantized zeros in the
  // whole-sequence decode: the two agree bit for bit only if both mean zero.
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false, /*static_convs=*/true);
  for (auto kind : {fb::ModalityKind::BODY, fb::ModalityKind::HAND, fb::ModalityKind::FACE})
    expect_streaming_equals_reference(file, kind);
  const ExampleFile causal(fb::PaddingMode::CAUSAL, 1, false, /*static_convs=*/true);
  expect_streaming_equals_reference(causal, fb::ModalityKind::BODY);

  // And the static path is the one that ran: its frames are not the dynamic file's.
  const ExampleFile dynamic(fb::PaddingMode::SYMMETRIC, 0, false);
  auto s = DecoderModel::prepare(file.modality(fb::ModalityKind::BODY));
  auto d = DecoderModel::prepare(dynamic.modality(fb::ModalityKind::BODY));
  ASSERT_TRUE(s.ok() && d.ok());
  ASSERT_TRUE(s->convs()[0].static_input());
  EXPECT_FALSE(d->convs()[0].static_input());
  const std::vector<int> tokens = random_tokens(9, s->codebook_size(), 5);
  auto a = reference_decode(*s, tokens.data(), 9);
  auto b = reference_decode(*d, tokens.data(), 9);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_NE(*a, *b);
}

TEST(StreamingDecoder, Fp32FramesEqualTheWholeSequenceDecode) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, true);
  expect_streaming_equals_reference(file, fb::ModalityKind::FACE);
  const ExampleFile causal(fb::PaddingMode::CAUSAL, 1, true);
  expect_streaming_equals_reference(causal, fb::ModalityKind::HAND);
}

TEST(StreamingDecoder, SymmetricLookAheadIsTheDecodersReach) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  auto model = DecoderModel::prepare(file.modality(fb::ModalityKind::BODY));
  ASSERT_TRUE(model.ok());
  // tiny: depth 3, dilations 9, 3, 1, down_t 2. Per stage at its rate r: the resblocks' right
  // padding 9 + 3 + 1 and the stage conv's 1 (at 2r); conv_in 1 at rate 1, conv_mid and
  // conv_out 1 each at rate 4. In frames: 4 + 13*4 + 1*2 + 13*2 + 1 + 1 + 1 = 87.
  EXPECT_EQ(model->lookahead_frames(), 87);
}

TEST(StreamingDecoder, DecodingAllocatesNothing) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  auto model = DecoderModel::prepare(file.modality(fb::ModalityKind::HAND));
  ASSERT_TRUE(model.ok());
  AlignedState memory(StreamingDecoder::state_bytes(*model));
  auto decoder = StreamingDecoder::create(*model, memory.data, memory.size);
  ASSERT_TRUE(decoder.ok());
  Status pushed, finished;
  EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD({
    for (int t = 0; t < 30; ++t)
      pushed = decoder->push(t % model->codebook_size(), nullptr, nullptr);
    finished = decoder->finish(nullptr, nullptr);
  });
  EXPECT_TRUE(pushed.is_ok() && finished.is_ok());
  EXPECT_EQ(decoder->released_frames(), 30 * model->frames_per_token());
}

TEST(StreamingDecoder, BadUseGetsAClearStatus) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  auto model = DecoderModel::prepare(file.modality(fb::ModalityKind::FACE));
  ASSERT_TRUE(model.ok());
  AlignedState memory(StreamingDecoder::state_bytes(*model));
  EXPECT_EQ(StreamingDecoder::create(*model, memory.data, memory.size - 1).status().code(),
            StatusCode::kArenaExhausted);
  EXPECT_EQ(StreamingDecoder::create(*model, memory.data + 8, memory.size).status().code(),
            StatusCode::kInvalidArgument);
  auto decoder = StreamingDecoder::create(*model, memory.data, memory.size);
  ASSERT_TRUE(decoder.ok());
  EXPECT_EQ(decoder->push(-1, nullptr, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(decoder->push(model->codebook_size(), nullptr, nullptr).code(),
            StatusCode::kInvalidArgument);
  ASSERT_TRUE(decoder->push(0, nullptr, nullptr).is_ok());
  ASSERT_TRUE(decoder->finish(nullptr, nullptr).is_ok());
  EXPECT_EQ(decoder->push(0, nullptr, nullptr).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(decoder->finish(nullptr, nullptr).code(), StatusCode::kFailedPrecondition);
  decoder->reset();
  EXPECT_TRUE(decoder->push(0, nullptr, nullptr).is_ok());
}

// Streams `count` random tokens through a fresh decoder of `model` (on `pool`); the frames.
std::vector<float> stream_tokens(const DecoderModel& model, const std::vector<int>& tokens,
                                 platform::ThreadPool* pool) {
  AlignedState memory(StreamingDecoder::state_bytes(model));
  auto decoder = StreamingDecoder::create(model, memory.data, memory.size, pool);
  EXPECT_TRUE(decoder.ok()) << decoder.status().message();
  if (!decoder.ok()) return {};
  Collected got;
  got.feature_dim = model.feature_dim();
  for (std::size_t t = 0; t < tokens.size(); ++t) {
    EXPECT_TRUE(decoder->push(tokens[t], collect, &got).is_ok());
    const int expected =
        std::max(0, static_cast<int>(t + 1) * model.frames_per_token() - model.lookahead_frames());
    EXPECT_EQ(decoder->released_frames(), expected) << "after token " << t;
  }
  EXPECT_TRUE(decoder->finish(collect, &got).is_ok());
  return got.frames;
}

// Largest |a - b| / (1 + |b|).
double max_relative_difference(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    worst = std::max(worst, std::fabs(double(a[i]) - b[i]) / (1.0 + std::fabs(double(b[i]))));
  }
  return worst;
}

void expect_xnnpack_streaming_near_reference(const ExampleFile& file, fb::ModalityKind kind,
                                             platform::ThreadPool* pool) {
  auto model = DecoderModel::prepare(file.modality(kind), DecoderBackend::kXnnpack);
  ASSERT_TRUE(model.ok()) << model.status().message();
  ASSERT_EQ(model->backend(), DecoderBackend::kXnnpack);
  for (int count : {1, 2, 7, 23}) {
    const std::vector<int> tokens = random_tokens(count, model->codebook_size(), 200 + count);
    auto offline = reference_decode(*model, tokens.data(), count);
    ASSERT_TRUE(offline.ok());
    const std::vector<float> got = stream_tokens(*model, tokens, pool);
    ASSERT_EQ(got.size(), offline->size()) << count << " tokens";
    EXPECT_LE(max_relative_difference(got, *offline), 1e-4) << count << " tokens";
  }
}

TEST(StreamingDecoder, XnnpackBackendFramesAreTheFloatDecodeOfTheDequantizedWeights) {
  platform::ThreadPool pool(2);
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  for (auto kind : {fb::ModalityKind::BODY, fb::ModalityKind::HAND, fb::ModalityKind::FACE})
    expect_xnnpack_streaming_near_reference(file, kind, &pool);
  for (int lookahead : {0, 1}) {
    const ExampleFile causal(fb::PaddingMode::CAUSAL, lookahead, false);
    expect_xnnpack_streaming_near_reference(causal, fb::ModalityKind::BODY, nullptr);
  }
  const ExampleFile fp32(fb::PaddingMode::SYMMETRIC, 0, true);
  expect_xnnpack_streaming_near_reference(fp32, fb::ModalityKind::FACE, &pool);
  const ExampleFile static_convs(fb::PaddingMode::SYMMETRIC, 0, false, /*static_convs=*/true);
  expect_xnnpack_streaming_near_reference(static_convs, fb::ModalityKind::HAND, &pool);
}

// The frames of `count` random tokens through t2mx's and XNNPACK's decoders of one modality.
struct BothBackends {
  std::vector<float> own, xnnpack;
};
BothBackends decode_with_both_backends(const ExampleFile& file, fb::ModalityKind kind, int count,
                                       std::uint32_t seed) {
  auto own = DecoderModel::prepare(file.modality(kind));
  auto xnn = DecoderModel::prepare(file.modality(kind), DecoderBackend::kXnnpack);
  EXPECT_TRUE(own.ok() && xnn.ok());
  if (!own.ok() || !xnn.ok()) return {};
  const std::vector<int> tokens = random_tokens(count, own->codebook_size(), seed);
  BothBackends f{stream_tokens(*own, tokens, nullptr), stream_tokens(*xnn, tokens, nullptr)};
  EXPECT_FALSE(f.own.empty());
  EXPECT_EQ(f.own.size(), f.xnnpack.size());
  return f;
}

TEST(StreamingDecoder, XnnpackBackendOnAnFp32FileDecodesAsTheOwnFloatKernels) {
  // Same float weights, two implementations: they agree to float rounding, so the XNNPACK
  // conv's weight layout and bias are the file's.
  const ExampleFile file(fb::PaddingMode::CAUSAL, 1, true);
  const BothBackends f = decode_with_both_backends(file, fb::ModalityKind::BODY, 11, 9);
  EXPECT_LE(max_relative_difference(f.xnnpack, f.own), 1e-4);
}

TEST(StreamingDecoder, XnnpackBackendOnAnInt8FileStaysNearTheInt8Path) {
  // XNNPACK keeps the activations in float where the own path quantizes each frame to int8:
  // close, not equal.
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  const BothBackends f = decode_with_both_backends(file, fb::ModalityKind::HAND, 13, 4);
  ASSERT_EQ(f.own.size(), f.xnnpack.size());
  double diff = 0, norm = 0;
  for (std::size_t i = 0; i < f.own.size(); ++i) {
    diff += (double(f.own[i]) - f.xnnpack[i]) * (double(f.own[i]) - f.xnnpack[i]);
    norm += double(f.own[i]) * f.own[i];
  }
  const double relative_rms = std::sqrt(diff / norm);
  EXPECT_GT(relative_rms, 0.0) << "the two paths should differ by int8 activation rounding";
  EXPECT_LT(relative_rms, 0.05);
}

TEST(StreamingDecoder, XnnpackBackendCreatesAndDecodesWithoutTheHeap) {
  const ExampleFile file(fb::PaddingMode::SYMMETRIC, 0, false);
  auto model =
      DecoderModel::prepare(file.modality(fb::ModalityKind::BODY), DecoderBackend::kXnnpack);
  ASSERT_TRUE(model.ok());
  EXPECT_GT(model->xnnpack_operator_bytes(0), 0u);
  EXPECT_GT(model->prepared_bytes(), 0u);
  platform::ThreadPool pool(2);
  AlignedState memory(StreamingDecoder::state_bytes(*model));
  EXPECT_EQ(StreamingDecoder::create(*model, memory.data, memory.size - 1, &pool).status().code(),
            StatusCode::kArenaExhausted);
  std::optional<StreamingDecoder> decoder;
  Status created = Status::error(StatusCode::kInternal, "not created");
  EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD({
    auto d = StreamingDecoder::create(*model, memory.data, memory.size, &pool);
    if (d.ok()) {
      decoder.emplace(std::move(d).value());
      created = Status::success();
    }
  });
  ASSERT_TRUE(created.is_ok());
  Status pushed, finished;
  EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD({
    for (int t = 0; t < 30; ++t)
      pushed = decoder->push(t % model->codebook_size(), nullptr, nullptr);
    finished = decoder->finish(nullptr, nullptr);
    decoder->reset();
    pushed = decoder->push(1, nullptr, nullptr);
  });
  EXPECT_TRUE(pushed.is_ok() && finished.is_ok());
}

}  // namespace
}  // namespace t2mx::vq
