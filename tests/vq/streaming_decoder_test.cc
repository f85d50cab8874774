// The streaming VQ decoders: token by token, every released frame equals the reference
// kernels' whole-sequence decode bit for bit, for symmetric and causal decoders, int8 and fp32
// files, on every CPU path; frames are released as soon as no future token can change them;
// nothing is allocated while decoding.
#include "runtime/vq/streaming_decoder.h"

#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "runtime/model/model.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::vq {
namespace {

// A loaded example model with its decoder settings changed before writing.
class ExampleFile {
 public:
  ExampleFile(fb::PaddingMode mode, int lookahead, bool fp32) {
    auto source = converter::make_example_float_model(converter::example_config("tiny"), 4);
    EXPECT_TRUE(source.ok());
    for (converter::FloatModality& m : source->modalities) {
      m.decoder.padding_mode = mode;
      m.decoder.lookahead_frames = static_cast<std::uint32_t>(lookahead);
    }
    converter::WriteOptions options;
    options.fp32 = fp32;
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
    EXPECT_EQ(std::memcmp(got.frames.data(), offline->data(), sizeof(float) * got.frames.size()), 0)
        << count << " tokens: streamed frames differ from the whole-sequence decode";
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

}  // namespace
}  // namespace t2mx::vq
