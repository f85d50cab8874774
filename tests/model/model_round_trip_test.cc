// Writer -> loader round trip: every field the writer puts in comes back through the loader
// (checked by re-serializing what the loader reads, and by reading values through the views).
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>

#include <cmath>
#include <cstdio>
#include <string>

#include "converter/model_writer/tensor_builders.h"
#include "runtime/kernels/int8_weight_packing.h"
#include "runtime/model/model.h"
#include "runtime/model/model_version.h"
#include "runtime/model/tensor_view.h"
#include "runtime/model/tensor_walk.h"
#include "tests/model/model_test_support.h"
#include "tests/support/scratch_files.h"

namespace t2mx::model {
namespace {

using testing::AlignedBytes;

TEST(ModelRoundTrip, EveryFieldSurvivesWriteAndLoad) {
  auto written = testing::tiny_model(7);
  // Optional fields the example leaves out: a source checkpoint and the canonical skeleton.
  auto source = std::make_unique<fb::SourceCheckpointT>();
  source->role = "body_vqvae";
  source->path = "checkpoints/body.pt";
  source->sha256 = std::string(64, 'a');
  written->provenance->sources.push_back(std::move(source));
  for (int i = 0; i < 165; ++i) written->canonical_rest_joints.push_back(0.01f * i);
  const auto bytes = converter::serialize_model(*written);
  AlignedBytes aligned(bytes);
  auto model = Model::load_from_bytes(aligned.data(), aligned.size());
  ASSERT_TRUE(model.ok()) << model.status().message();
  // Unpack everything the loader exposes and write it again: identical bytes means no field
  // was lost or changed (the builder is deterministic).
  std::unique_ptr<fb::ModelT> unpacked(model->file().UnPack());
  EXPECT_EQ(converter::serialize_model(*unpacked), bytes);
  EXPECT_FALSE(model->owns_bytes());
  EXPECT_EQ(model->data(), aligned.data());
}

TEST(ModelRoundTrip, ViewsPointIntoTheBytesAndHoldTheWrittenValues) {
  auto written = testing::tiny_model(3);
  const auto bytes = converter::serialize_model(*written);
  AlignedBytes aligned(bytes);
  auto model = Model::load_from_bytes(aligned.data(), aligned.size());
  ASSERT_TRUE(model.ok()) << model.status().message();

  EXPECT_EQ(model->version().major(), kSchemaMajor);
  EXPECT_EQ(model->version().minor(), kSchemaMinor);
  EXPECT_EQ(model->file().fps(), 30u);
  EXPECT_EQ(model->file().downsampling(), 4u);
  EXPECT_EQ(model->file().max_tokens(), 128u);
  EXPECT_EQ(model->file().end_token(), 32u);
  EXPECT_EQ(model->file().pad_token(), 33u);
  const auto* provenance = model->file().provenance();
  EXPECT_TRUE(provenance->random_weights());
  EXPECT_EQ(provenance->seed(), 3u);
  EXPECT_NE(std::string(provenance->description()->c_str()).find("seeded random"),
            std::string::npos);
  EXPECT_STREQ(provenance->converter_version()->c_str(), t2mx_version_string());

  // An int8 weight: same bytes, scales and dequantized values, read in place.
  const fb::GptBranch* hand = model->branch("hand");
  ASSERT_NE(hand, nullptr);
  EXPECT_EQ(hand->modality(), fb::ModalityKind::HAND);
  EXPECT_EQ(model->branch("tail"), nullptr);
  const TensorView head = view_of(hand->head()->weight());
  const fb::TensorT& head_written = *written->gpt->branches[1]->head->weight;
  ASSERT_EQ(head.dtype, fb::DType::INT8);
  ASSERT_EQ(head.rank, 2u);
  EXPECT_EQ(head.shape[0], 33u);
  EXPECT_EQ(head.shape[1], 32u);
  EXPECT_GE(head.as<std::int8_t>(), reinterpret_cast<const std::int8_t*>(aligned.data()));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(head.data) % 64, 0u);
  // Packed for the kernels: element (o, i) is at the layout's offset, not o * in + i.
  ASSERT_EQ(head.layout, fb::TensorLayout::INT8_GEMM_16X4);
  const kernels::PackedWeightShape packed{33, 1, 32};
  EXPECT_EQ(head.bytes, packed.bytes());
  for (std::size_t i = 0; i < head.elements(); i += 97) {
    const int row = static_cast<int>(i / head.shape[1]), col = static_cast<int>(i % head.shape[1]);
    EXPECT_FLOAT_EQ(head.as<std::int8_t>()[packed.offset(row, 0, col)] * head.scales[row],
                    converter::dequantized_value(head_written, i));
  }
  // An fp16 tensor and an fp32 tensor.
  const TensorView pos = view_of(model->text_encoder().positional_embedding());
  ASSERT_EQ(pos.dtype, fb::DType::FP16);
  EXPECT_FLOAT_EQ(converter::half_to_float(pos.as<std::uint16_t>()[5]),
                  converter::dequantized_value(*written->text_encoder->positional_embedding, 5));
  const fb::Modality* face = model->modality(fb::ModalityKind::FACE);
  ASSERT_NE(face, nullptr);
  EXPECT_EQ(face->feature_dim(), 56u);
  EXPECT_STREQ(face->segments()->Get(1)->name()->c_str(), "expression");
  const TensorView std_view = view_of(face->std());
  EXPECT_FLOAT_EQ(std_view.as<float>()[10],
                  converter::dequantized_value(*written->modalities[2]->std, 10));
  // The tokenizer's CLIP layout.
  const auto* tokenizer = model->text_encoder().tokenizer();
  EXPECT_EQ(tokenizer->vocab()->size(), model->text_encoder().vocab_size());
  EXPECT_STREQ(tokenizer->vocab()->Get(tokenizer->eot_token())->c_str(), "<|endoftext|>");
  EXPECT_STREQ(tokenizer->vocab()->Get(0)->c_str(), "!");
}

TEST(ModelRoundTrip, ExampleIsDeterministicInItsSeed) {
  EXPECT_EQ(testing::tiny_model_bytes(5), testing::tiny_model_bytes(5));
  EXPECT_NE(testing::tiny_model_bytes(5), testing::tiny_model_bytes(6));
}

TEST(ModelRoundTrip, LoadMapsAFileWrittenAtomically) {
  const std::string folder = test_support::scratch_folder("out");
  const std::string path = folder + "/round_trip.t2mx";
  auto written = testing::tiny_model(2);
  ASSERT_TRUE(converter::write_model_file(path, *written).is_ok());
  // No temporary left behind.
  int entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().filename(), "round_trip.t2mx");
    ++entries;
  }
  EXPECT_EQ(entries, 1);
  auto model = Model::load(path.c_str());
  ASSERT_TRUE(model.ok()) << model.status().message();
  EXPECT_TRUE(model->owns_bytes());
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(model->data()) % 64, 0u);
  // Moving the model keeps its views valid (the mapping does not move).
  const std::uint8_t* before = model->data();
  Model moved = std::move(model).value();
  EXPECT_EQ(moved.data(), before);
  EXPECT_EQ(moved.gpt().branches()->size(), 3u);
  std::remove(path.c_str());
}

TEST(ModelRoundTrip, LoadOfAMissingFileNamesThePath) {
  auto model = Model::load("/nonexistent/dir/model.t2mx");
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.status().code(), StatusCode::kNotFound);
  EXPECT_NE(std::string(model.status().message()).find("/nonexistent/dir/model.t2mx"),
            std::string::npos);
}

TEST(ModelRoundTrip, TensorWalkVisitsEveryTensorOnceWithItsPath) {
  const auto bytes = testing::tiny_model_bytes(1);
  AlignedBytes aligned(bytes);
  auto model = Model::load_from_bytes(aligned.data(), aligned.size());
  ASSERT_TRUE(model.ok());
  std::size_t count = 0, data_bytes = 0;
  bool saw_head = false, saw_decoder = false;
  for_each_tensor(model->file(), [&](const char* module, const char* path, const fb::Tensor& t) {
    ++count;
    data_bytes += t.data()->size();
    if (std::string(path) == "gpt.branches[2].head.weight") saw_head = std::string(module) == "gpt";
    if (std::string(path) == "modalities[1].decoder.stages[1].res_blocks[2].conv2.bias")
      saw_decoder = std::string(module) == "hand";
  });
  EXPECT_TRUE(saw_head);
  EXPECT_TRUE(saw_decoder);
  // text: 2 emb + 2 blocks x 16 + 2 + 1; gpt: cond 2 + input table 1 + 2 blocks x 16 +
  // 3 x (16 + 2 + 1); each modality: 3 + conv_in 2 + 2 stages x (3 x 4 + 2) + 2 + 2.
  EXPECT_EQ(count, (2u + 32 + 2 + 1) + (2 + 1 + 32 + 3 * 19) + 3 * (3 + 2 + 28 + 4));
  EXPECT_LT(data_bytes, bytes.size());
}

TEST(TensorBuilders, HalfConversionRoundsToNearestEven) {
  EXPECT_EQ(converter::float_to_half(1.0f), 0x3c00);
  EXPECT_EQ(converter::float_to_half(-2.0f), 0xc000);
  EXPECT_EQ(converter::float_to_half(65504.0f), 0x7bff);
  EXPECT_EQ(converter::float_to_half(1e6f), 0x7c00);
  EXPECT_EQ(converter::float_to_half(std::ldexp(1.0f, -24)), 0x0001);
  // 1 + 2^-11 is halfway between 1 and the next half: ties to even (1.0).
  EXPECT_EQ(converter::float_to_half(1.0f + std::ldexp(1.0f, -11)), 0x3c00);
  EXPECT_EQ(converter::float_to_half(1.0f + 3 * std::ldexp(1.0f, -11)), 0x3c02);
  EXPECT_FLOAT_EQ(converter::half_to_float(0x3555), 0.333251953125f);
  EXPECT_TRUE(std::isnan(converter::half_to_float(converter::float_to_half(NAN))));
}

TEST(TensorBuilders, PerChannelQuantizationUsesEachRowsMaximum) {
  const std::vector<float> w = {1.0f, -0.5f, 0.25f, 0.0f, 0.0f, 0.0f};
  const fb::TensorT t = converter::quantize_per_channel(w, {2, 3}, 0);
  ASSERT_EQ(t.scales.size(), 2u);
  EXPECT_FLOAT_EQ(t.scales[0], 1.0f / 127.0f);
  EXPECT_FLOAT_EQ(t.scales[1], 1.0f / 127.0f);  // all-zero row keeps a positive scale
  EXPECT_EQ(static_cast<std::int8_t>(t.data[0]), 127);
  EXPECT_EQ(static_cast<std::int8_t>(t.data[1]), -64);  // -63.5 rounds to even
  EXPECT_EQ(static_cast<std::int8_t>(t.data[2]), 32);   // 31.75
  EXPECT_NEAR(converter::dequantized_value(t, 2), 0.25f, 0.5f / 127.0f);
}

}  // namespace
}  // namespace t2mx::model
