// The loader against damaged and inconsistent files: a table of corruptions (each its own
// expected code and message naming the field), a truncation sweep, a misaligned base, version
// rules, and seeded random byte flips that must never crash (run under ASan/UBSan and QEMU).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "converter/model_writer/tensor_builders.h"
#include "runtime/model/model.h"
#include "tests/model/model_test_support.h"

namespace t2mx::model {
namespace {

using testing::AlignedBytes;

struct Corruption {
  const char* name;
  std::function<void(fb::ModelT&)> edit_model;                 // applied before serializing
  std::function<void(std::vector<std::uint8_t>&)> edit_bytes;  // applied after
  StatusCode code;
  const char* message;  // must appear in the Status message
};

std::uint32_t read_u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}
void write_u32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  std::memcpy(b.data() + at, &v, 4);
}

// Byte offset of the root table's vtable entry for field `index`.
std::size_t root_vtable_entry(const std::vector<std::uint8_t>& b, int index) {
  const std::uint32_t root = read_u32(b, 0);
  std::int32_t to_vtable;
  std::memcpy(&to_vtable, b.data() + root, 4);
  return static_cast<std::size_t>(static_cast<std::int64_t>(root) - to_vtable) + 4 + 2 * index;
}

// Offset of the text tokenizer's vocab vector (its length prefix) in a good file.
std::size_t vocab_vector_offset(const std::vector<std::uint8_t>& b) {
  AlignedBytes aligned(b);
  const auto* vocab = fb::GetModel(aligned.data())->text_encoder()->tokenizer()->vocab();
  return static_cast<std::size_t>(reinterpret_cast<const std::uint8_t*>(vocab) - aligned.data());
}

// The same flatbuffer with 8 bytes inserted after the header: every offset stays valid (all
// are relative, and 8-byte scalars stay 8-aligned) but every weight buffer moves off 64.
void shift_body_by_8(std::vector<std::uint8_t>& b) {
  const std::uint32_t root = read_u32(b, 0);
  b.insert(b.begin() + 8, 8, 0);
  write_u32(b, 0, root + 8);
  flatbuffers::GetMutableRoot<flatbuffers::Table>(b.data())->SetField<std::uint64_t>(
      fb::Model::VT_FILE_SIZE, b.size(), 0);
}

fb::TransformerBlockT& gpt_block(fb::ModelT& m, int branch, int block) {
  return *m.gpt->branches[branch]->blocks[block];
}

const Corruption kCorruptions[] = {
    {"WrongIdentifier", nullptr, [](auto& b) { std::memcpy(b.data() + 4, "T2MZ", 4); },
     StatusCode::kInvalidFile, "file identifier: 'T2MZ', expected 'T2MX'"},
    {"ShorterThanHeader", nullptr, [](auto& b) { b.resize(6); }, StatusCode::kInvalidFile,
     "file: 6 bytes, shorter than the 8-byte flatbuffer header"},
    {"FlippedRootOffset", nullptr, [](auto& b) { b[3] ^= 0x40; }, StatusCode::kInvalidFile,
     "header: root table damaged"},
    {"BytesAppended", nullptr, [](auto& b) { b.insert(b.end(), 64, 0); }, StatusCode::kInvalidFile,
     "recorded, but the file has"},
    {"FutureMajorVersion", [](fb::ModelT& m) { *m.version = fb::SchemaVersion(3, 0); }, nullptr,
     StatusCode::kUnsupportedVersion, "version: 3.0, this runtime reads 2.x"},
    {"PastMajorVersion", [](fb::ModelT& m) { *m.version = fb::SchemaVersion(1, 0); }, nullptr,
     StatusCode::kUnsupportedVersion, "version: 1.0, this runtime reads 2.x"},
    {"RequiredFieldRemovedFromRootTable", nullptr,
     [](auto& b) {
       const std::size_t entry = root_vtable_entry(b, 7);  // text_encoder
       b[entry] = 0;
       b[entry + 1] = 0;
     },
     StatusCode::kInvalidFile, "flatbuffers verification failed"},
    {"VectorLengthPastTheEnd", nullptr,
     [](auto& b) { write_u32(b, vocab_vector_offset(b), 0x00ffffff); }, StatusCode::kInvalidFile,
     "flatbuffers verification failed"},
    {"MisalignedWeightBuffers", nullptr, shift_body_by_8, StatusCode::kInvalidFile,
     "modalities[0].mean: data at file offset"},
    {"InconsistentShape",
     [](fb::ModelT& m) {
       *gpt_block(m, 1, 0).attn->query->weight =
           converter::quantize_per_channel(std::vector<float>(32 * 31, 0.5f), {32, 31}, 0);
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.branches[1].blocks[0].attn.query.weight: shape [32,31], expected [32,32]"},
    {"DataShorterThanShape",
     [](fb::ModelT& m) { m.gpt->branches[0]->head->weight->data.pop_back(); }, nullptr,
     StatusCode::kInvalidFile,
     "gpt.branches[0].head.weight: data has 1535 bytes, the packed shape needs 1536"},
    {"NanScale",
     [](fb::ModelT& m) {
       m.text_encoder->blocks[1]->mlp->fc->weight->scales[3] =
           std::numeric_limits<float>::quiet_NaN();
     },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.blocks[1].mlp.fc.weight.scales[3]: nan, expected finite and > 0"},
    {"NegativeStaticActivationScale",
     [](fb::ModelT& m) {
       auto& q = *m.gpt->base_blocks[1]->attn->key->input_quant;
       q.kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
       q.scale = -1.0f;
     },
     nullptr, StatusCode::kInvalidFile, "gpt.base_blocks[1].attn.key.input_quant: scale -1"},
    // One tensor, one quantization: query, key and value quantize ln1's output alike.
    {"AttentionInputQuantizedTwoWays",
     [](fb::ModelT& m) {
       auto& key = *m.gpt->base_blocks[1]->attn->key;
       key.input_quant->kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
       key.input_quant->scale = 0.05f;
       key.bias.reset();  // a static input takes an int32 bias or none
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.base_blocks[1].attn.key.input_quant: STATIC_PER_TENSOR (scale 0.05, zero point 0), but "
     "query reads the same input as DYNAMIC_PER_ROW (scale 0, zero point 0): a tensor has one "
     "quantization"},
    {"TextAttentionStaticScalesThatDisagree",
     [](fb::ModelT& m) {
       for (auto* layer : {m.text_encoder->blocks[0]->attn->query.get(),
                           m.text_encoder->blocks[0]->attn->key.get(),
                           m.text_encoder->blocks[0]->attn->value.get()}) {
         layer->input_quant->kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
         layer->input_quant->scale = 0.05f;
         layer->bias.reset();
       }
       m.text_encoder->blocks[0]->attn->value->input_quant->scale = 0.06f;
     },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.blocks[0].attn.value.input_quant: STATIC_PER_TENSOR (scale 0.06, zero point "
     "0), but query reads the same input as STATIC_PER_TENSOR (scale 0.05, zero point 0): a "
     "tensor has one quantization"},
    // Schema 2.0's rules: packed int8 layer weights, feature layouts, the tokenizer's hash.
    {"Int8LayerWeightNotPacked",
     [](fb::ModelT& m) {
       auto& w = *m.gpt->base_blocks[0]->mlp->fc->weight;
       w.layout = fb::TensorLayout::ROW_MAJOR;
       w.data.resize(128 * 32);
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.base_blocks[0].mlp.fc.weight.layout: ROW_MAJOR, expected INT8_GEMM_16X4"},
    {"LookupTablePacked",
     [](fb::ModelT& m) { m.gpt->token_embedding->layout = fb::TensorLayout::INT8_GEMM_16X4; },
     nullptr, StatusCode::kInvalidFile,
     "gpt.token_embedding.layout: INT8_GEMM_16X4, expected ROW_MAJOR"},
    {"UnknownTensorLayout",
     [](fb::ModelT& m) {
       m.text_encoder->ln_final->weight->layout = static_cast<fb::TensorLayout>(7);
     },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.ln_final.weight.layout: unknown TensorLayout value 7"},
    {"PackedPaddingNotZero",
     [](fb::ModelT& m) {
       // Head [33, 32]: output 33 is in the third block, whose lanes 1..15 are padding.
       auto& w = *m.gpt->branches[2]->head->weight;
       w.data[2 * 8 * 64 + 5 * 4] = 3;
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.branches[2].head.weight.data: padding byte 1044 (tap 0, output 37, input 0) is 3, "
     "expected 0"},
    {"Int8WeightOfMinus128",
     [](fb::ModelT& m) { m.text_encoder->blocks[0]->attn->value->weight->data[70] = 0x80; },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.blocks[0].attn.value.weight.data: byte 70 is -128"},
    {"QuantAxisOnAFloatTensor", [](fb::ModelT& m) { m.modalities[0]->codebook->quant_axis = 1; },
     nullptr, StatusCode::kInvalidFile,
     "modalities[0].codebook.quant_axis: 1 on a fp32 tensor, expected 0"},
    {"HumanMl3dLayoutOnAHand",
     [](fb::ModelT& m) { m.modalities[1]->feature_layout = fb::FeatureLayout::HUMANML3D_263; },
     nullptr, StatusCode::kInvalidFile,
     "modalities[1].feature_layout: HUMANML3D_263, but only BODY has that layout"},
    {"BodyOf263WithTheT2mxLayout", [](fb::ModelT& m) { m.modalities[0]->feature_dim = 263; },
     nullptr, StatusCode::kInvalidFile,
     "modalities[0].feature_dim: 263, expected 260 for BODY with the T2MX layout"},
    {"UnknownLayoutVersion", [](fb::ModelT& m) { m.modalities[2]->layout_version = 2; }, nullptr,
     StatusCode::kInvalidFile,
     "modalities[2].layout_version: 2, this reader knows version 1 of T2MX"},
    {"MergesEditedAfterHashing",
     [](fb::ModelT& m) {
       std::swap(m.text_encoder->tokenizer->merges[3], m.text_encoder->tokenizer->merges[4]);
       std::swap(m.text_encoder->tokenizer->vocab[515], m.text_encoder->tokenizer->vocab[516]);
     },
     nullptr, StatusCode::kInvalidFile, "text_encoder.tokenizer.merges_sha256: '"},
    {"MergesHashMissing", [](fb::ModelT& m) { m.text_encoder->tokenizer->merges_sha256.clear(); },
     nullptr, StatusCode::kInvalidFile, "text_encoder.tokenizer.merges_sha256: missing"},
    {"ZeroStd", [](fb::ModelT& m) { std::memset(m.modalities[2]->std->data.data() + 16, 0, 4); },
     nullptr, StatusCode::kInvalidFile, "modalities[2].std[4]: 0, expected finite and > 0"},
    {"WrongFeatureDim", [](fb::ModelT& m) { m.modalities[1]->feature_dim = 181; }, nullptr,
     StatusCode::kInvalidFile, "modalities[1].feature_dim: 181, expected 180 for HAND"},
    {"SegmentsLeaveAGap", [](fb::ModelT& m) { m.modalities[0]->segments[2]->offset += 1; }, nullptr,
     StatusCode::kInvalidFile, "modalities[0].segments[2]: 'velocities' starts at 68, expected 67"},
    {"DecoderDilationMismatch",
     [](fb::ModelT& m) { m.modalities[0]->decoder->stages[0]->res_blocks[1]->conv1->dilation = 9; },
     nullptr, StatusCode::kInvalidFile,
     "modalities[0].decoder.stages[0].res_blocks[1].conv1.dilation: 9, expected 3"},
    {"HeadWithBias",
     [](fb::ModelT& m) {
       m.gpt->branches[2]->head->bias =
           std::make_unique<fb::TensorT>(converter::float_tensor(std::vector<float>(33), {33}));
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.branches[2].head.bias: present, but this layer has no bias"},
    {"DuplicateBranchName", [](fb::ModelT& m) { m.gpt->branches[2]->name = "body"; }, nullptr,
     StatusCode::kInvalidFile, "gpt.branches[2].name: 'body' repeats branches[0]"},
    {"BranchWithoutItsModality", [](fb::ModelT& m) { m.modalities.pop_back(); }, nullptr,
     StatusCode::kInvalidFile, "gpt.branches[2].modality: FACE, but the file has no such modality"},
    {"MergeMissingFromVocab", [](fb::ModelT& m) { m.text_encoder->tokenizer->vocab[515] = "zz"; },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.tokenizer.vocab[515]: is not merges[3] joined"},
    {"Int8LayerWithFloatInput",
     [](fb::ModelT& m) {
       m.text_encoder->blocks[0]->attn->query->input_quant->kind = fb::ActivationQuantKind::FLOAT;
     },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.blocks[0].attn.query.input_quant: FLOAT, but an int8 layer needs"},
    {"Int32BiasWithDynamicInput",
     [](fb::ModelT& m) { m.text_encoder->blocks[0]->attn->out->bias->dtype = fb::DType::INT32; },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.blocks[0].attn.out.bias: dtype int32, expected fp32"},
    {"UnknownDType",
     [](fb::ModelT& m) { m.gpt->cond_projection->weight->dtype = static_cast<fb::DType>(9); },
     nullptr, StatusCode::kInvalidFile, "gpt.cond_projection.weight: unknown DType value 9"},
    {"UnknownDTypeFromNewerMinor",
     [](fb::ModelT& m) {
       *m.version = fb::SchemaVersion(2, 3);
       m.gpt->cond_projection->weight->dtype = static_cast<fb::DType>(9);
     },
     nullptr, StatusCode::kUnsupportedVersion,
     "gpt.cond_projection.weight: DType value 9 is newer than this reader (file minor 3 > 0)"},
    {"PadTokenNotEndPlusOne", [](fb::ModelT& m) { m.pad_token = 40; }, nullptr,
     StatusCode::kInvalidFile, "pad_token: 40, expected end_token + 1 = 33"},
    {"EndTokenNotCodebookSize",
     [](fb::ModelT& m) {
       m.end_token = 31;
       m.pad_token = 32;
     },
     nullptr, StatusCode::kInvalidFile, "modalities[0].codebook_size: 32, expected end_token 31"},
    {"BlockSizeTooSmall", [](fb::ModelT& m) { m.gpt->block_size = 100; }, nullptr,
     StatusCode::kInvalidFile, "gpt.block_size: 100, expected >= max_tokens + 1 = 129"},
    {"CodebookShapeDisagreesWithCodeDim", [](fb::ModelT& m) { m.modalities[1]->code_dim = 8; },
     nullptr, StatusCode::kInvalidFile, "modalities[1].codebook: shape [32,16], expected [32,8]"},
    {"DownsamplingNotAPowerOfTwo", [](fb::ModelT& m) { m.downsampling = 3; }, nullptr,
     StatusCode::kInvalidFile, "downsampling: 3, expected a power of two"},
    {"DecoderStagesDisagreeWithDownsampling", [](fb::ModelT& m) { m.downsampling = 8; }, nullptr,
     StatusCode::kInvalidFile,
     "modalities[0].decoder.down_t: 2, expected 2^down_t == downsampling 8"},
    {"LayerNormOfWrongWidth",
     [](fb::ModelT& m) {
       m.gpt->base_blocks[1]->ln2 =
           converter::make_layer_norm(std::vector<float>(31, 1.0f), std::vector<float>(31, 0.0f));
     },
     nullptr, StatusCode::kInvalidFile, "gpt.base_blocks[1].ln2.weight: shape [31], expected [32]"},
    {"HeadsDoNotDivideWidth", [](fb::ModelT& m) { m.text_encoder->num_heads = 3; }, nullptr,
     StatusCode::kInvalidFile, "text_encoder.num_heads: 3 does not divide width 32"},
    {"CanonicalRestJointsOfWrongLength",
     [](fb::ModelT& m) { m.canonical_rest_joints.assign(10, 0.1f); }, nullptr,
     StatusCode::kInvalidFile, "canonical_rest_joints: 10 values, expected 165"},
    {"SymmetricDecoderWithLookahead",
     [](fb::ModelT& m) { m.modalities[2]->decoder->lookahead_frames = 2; }, nullptr,
     StatusCode::kInvalidFile, "modalities[2].decoder.lookahead_frames: 2 with SYMMETRIC padding"},
    {"ConvPaddingInconsistent",
     [](fb::ModelT& m) { m.modalities[1]->decoder->conv_out->padding = 0; }, nullptr,
     StatusCode::kInvalidFile, "modalities[1].decoder.conv_out.padding: 0, expected 1"},
    // Issue 16: files the old verifier accepted but the kernels could not run safely.
    {"ConvReductionPastExactInt32Accumulation",
     [](fb::ModelT& m) {
       // conv_in [32, code_dim, 3]: 21846 x 3 = 65538 products per output, past 65536.
       m.modalities[1]->code_dim = 21846;
       *m.modalities[1]->codebook =
           converter::fp16_tensor(std::vector<float>(32 * 21846, 0.0f), {32, 21846});
     },
     nullptr, StatusCode::kInvalidFile,
     "modalities[1].decoder.conv_in.weight: reduction length 65538 (inputs x taps), expected "
     "<= 65536"},
    {"Int32BiasWithoutRoomForTheAccumulator",
     [](fb::ModelT& m) {
       // conv_out [260, 32, 3] with static int8 input: its bias is int32, added to
       // accumulators of up to 96 x 127 x 255.
       auto& conv = *m.modalities[0]->decoder->conv_out;
       conv.input_quant->kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
       conv.input_quant->scale = 0.05f;
       std::vector<std::int32_t> bias(260, 100);
       bias[5] = std::numeric_limits<std::int32_t>::max();
       conv.bias->dtype = fb::DType::INT32;
       conv.bias->data.resize(4 * bias.size());
       std::memcpy(conv.bias->data.data(), bias.data(), conv.bias->data.size());
     },
     nullptr, StatusCode::kInvalidFile,
     "modalities[0].decoder.conv_out.bias[5]: 2147483647, expected |bias| <= 2144374687"},
    {"MaxTokensPastTheLimit",
     [](fb::ModelT& m) {
       m.max_tokens = 5000;
       m.gpt->block_size = 5001;
     },
     nullptr, StatusCode::kInvalidFile, "max_tokens: 5000, expected <= 4096"},
    {"LongestMotionPastTheFrameLimit", [](fb::ModelT& m) { m.downsampling = 4096; }, nullptr,
     StatusCode::kInvalidFile,
     "max_tokens: 128 tokens x downsampling 4096 = 524288 frames, expected <= 262144"},
    {"BlockSizePastTheLimit", [](fb::ModelT& m) { m.gpt->block_size = 5000; }, nullptr,
     StatusCode::kInvalidFile, "gpt.block_size: 5000, expected <= 4097"},
    {"LookaheadPastTheLimit",
     [](fb::ModelT& m) {
       m.modalities[2]->decoder->padding_mode = fb::PaddingMode::CAUSAL;
       m.modalities[2]->decoder->lookahead_frames = 5000;
     },
     nullptr, StatusCode::kInvalidFile,
     "modalities[2].decoder.lookahead_frames: 5000, expected <= 4096"},
    {"FpsPastTheLimit", [](fb::ModelT& m) { m.fps = 5000; }, nullptr, StatusCode::kInvalidFile,
     "fps: 5000, expected <= 1000"},
    {"NanInACodebook",
     [](fb::ModelT& m) {
       const float nan = std::numeric_limits<float>::quiet_NaN();
       std::memcpy(m.modalities[1]->codebook->data.data() + 4 * 5, &nan, 4);
     },
     nullptr, StatusCode::kInvalidFile,
     "modalities[1].codebook.data: element 5 is nan, expected finite"},
    {"InfinityInALayerNorm",
     [](fb::ModelT& m) {
       const float inf = std::numeric_limits<float>::infinity();
       std::memcpy(m.gpt->base_blocks[0]->ln1->weight->data.data() + 4 * 2, &inf, 4);
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.base_blocks[0].ln1.weight.data: element 2 is inf, expected finite"},
    {"NanInAnFp16Weight",
     [](fb::ModelT& m) {
       std::vector<float> table(34 * 32, 0.25f);
       table[7] = std::numeric_limits<float>::quiet_NaN();
       *m.gpt->token_embedding = converter::fp16_tensor(table, {34, 32});
     },
     nullptr, StatusCode::kInvalidFile,
     "gpt.token_embedding.data: element 7 is nan (fp16 bits 0x7e00), expected finite"},
    {"InfiniteStaticOutputScale",
     [](fb::ModelT& m) {
       auto& q = *m.modalities[0]->decoder->conv_mid->output_quant;
       q.kind = fb::ActivationQuantKind::STATIC_PER_TENSOR;
       q.scale = std::numeric_limits<float>::infinity();
     },
     nullptr, StatusCode::kInvalidFile,
     "modalities[0].decoder.conv_mid.output_quant: scale inf, expected finite and > 0"},
    {"DuplicateMerge",
     [](fb::ModelT& m) {
       auto& t = *m.text_encoder->tokenizer;
       t.merges[5] = t.merges[3];
       t.vocab[512 + 5] = t.vocab[512 + 3];
     },
     nullptr, StatusCode::kInvalidFile,
     "text_encoder.tokenizer.merges[5]: repeats merges[3] (each merge has one rank)"},
};

void PrintTo(const Corruption& c, std::ostream* os) {
  *os << c.name;
}

class CorruptModel : public ::testing::TestWithParam<Corruption> {};

TEST_P(CorruptModel, IsRejectedWithItsCodeAndFieldName) {
  const Corruption& c = GetParam();
  auto model = testing::tiny_model(11);
  if (c.edit_model) c.edit_model(*model);
  auto bytes = converter::serialize_model(*model);
  if (c.edit_bytes) c.edit_bytes(bytes);
  AlignedBytes aligned(bytes);
  auto loaded = Model::load_from_bytes(aligned.data(), aligned.size());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), c.code) << loaded.status().message();
  EXPECT_NE(std::string(loaded.status().message()).find(c.message), std::string::npos)
      << "message: " << loaded.status().message() << "\nexpected to contain: " << c.message;
}

INSTANTIATE_TEST_SUITE_P(Table, CorruptModel, ::testing::ValuesIn(kCorruptions),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(ModelLoader, UncorruptedFixtureLoads) {
  const auto bytes = testing::tiny_model_bytes(11);
  AlignedBytes aligned(bytes);
  auto loaded = Model::load_from_bytes(aligned.data(), aligned.size());
  EXPECT_TRUE(loaded.ok()) << loaded.status().message();
}

TEST(ModelLoader, MisalignedBaseAddressIsRejectedAsABadArgument) {
  const auto bytes = testing::tiny_model_bytes(1);
  AlignedBytes shifted(bytes, 1);
  auto loaded = Model::load_from_bytes(shifted.data(), shifted.size());
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(loaded.status().message()).find("not 64-byte aligned"), std::string::npos);
}

TEST(ModelLoader, NullBytesAreABadArgument) {
  auto loaded = Model::load_from_bytes(nullptr, 100);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidArgument);
}

TEST(ModelLoader, NewerMinorVersionOfTheSameMajorLoads) {
  auto model = testing::tiny_model(1);
  *model->version = fb::SchemaVersion(2, 9);
  const auto bytes = converter::serialize_model(*model);
  AlignedBytes aligned(bytes);
  auto loaded = Model::load_from_bytes(aligned.data(), aligned.size());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->version().minor(), 9);
}

TEST(ModelLoader, TruncationAtAnyLengthIsRejected) {
  const auto bytes = testing::tiny_model_bytes(1);
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n < 256; ++n) lengths.push_back(n);
  for (std::size_t n = 256; n < bytes.size(); n += bytes.size() / 300) lengths.push_back(n);
  for (std::size_t n = bytes.size() - 64; n < bytes.size(); ++n) lengths.push_back(n);
  for (std::size_t n : lengths) {
    std::vector<std::uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    AlignedBytes aligned(cut);
    auto loaded = Model::load_from_bytes(aligned.data(), n);
    ASSERT_FALSE(loaded.ok()) << "truncated to " << n << " of " << bytes.size() << " bytes";
    EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidFile) << n;
    EXPECT_GT(std::strlen(loaded.status().message()), 10u) << n;
  }
}

TEST(ModelLoader, RandomByteFlipsNeverCrash) {
  const auto bytes = testing::tiny_model_bytes(1);
  std::uint64_t state = 0x5eed;
  auto next = [&state] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return state >> 33;
  };
  int rejected = 0, accepted = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<std::uint8_t> damaged = bytes;
    const int flips = 1 + static_cast<int>(next() % 4);
    // Half the trials aim at the first 4 KiB, where the root table and vtables live.
    const std::size_t range =
        trial % 2 ? damaged.size() : std::min<std::size_t>(4096, damaged.size());
    for (int f = 0; f < flips; ++f)
      damaged[next() % range] ^= static_cast<std::uint8_t>(1u << (next() % 8));
    AlignedBytes aligned(damaged);
    auto loaded = Model::load_from_bytes(aligned.data(), aligned.size());
    if (loaded.ok()) {
      ++accepted;  // a flip inside weight values is a valid (different) model
      continue;
    }
    ++rejected;
    const StatusCode code = loaded.status().code();
    EXPECT_TRUE(code == StatusCode::kInvalidFile || code == StatusCode::kUnsupportedVersion)
        << loaded.status().message();
    EXPECT_GT(std::strlen(loaded.status().message()), 10u);
  }
  EXPECT_GT(rejected, 20);
  EXPECT_GT(accepted, 0);
}

}  // namespace
}  // namespace t2mx::model
