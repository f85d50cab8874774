// CLIP text encoder: output is the projected feature at the end-of-text index, the transformer is
// causal, contexts from the tokenizer batch correctly, and weights load by CLIP's names from a
// TorchScript file (made here in C++, in the format torch.jit.save writes).
#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <string>

#include <torch/script.h>
#include <torch/torch.h>

#include "tests/support/scratch_files.h"
#include "training/models/text_encoder.h"

namespace t2mx::models {
namespace {

TextEncoderConfig tiny_text() {
  TextEncoderConfig c;
  c.vocab_size = 50;
  c.context_length = 8;
  c.width = 16;
  c.layers = 2;
  c.heads = 2;
  c.output_dim = 6;
  return c;
}

TEST(ClipTextEncoder, OutputIsTheProjectedFeatureAtTheEndOfTextToken) {
  torch::manual_seed(0);
  ClipTextEncoder encoder(tiny_text());
  // <|startoftext|> = 48, <|endoftext|> = 49 in this tiny vocabulary; zeros after.
  const torch::Tensor ids =
      torch::tensor({{48, 5, 7, 49, 0, 0, 0, 0}, {48, 9, 3, 4, 2, 49, 0, 0}}, torch::kLong);
  const torch::Tensor eot = torch::tensor({3, 5}, torch::kLong);
  const torch::Tensor out = encoder(ids, eot);
  ASSERT_EQ(out.sizes(), torch::IntArrayRef({2, 6}));
  const torch::Tensor features = encoder->token_features(ids);
  EXPECT_TRUE(torch::allclose(out[0], features[0][3].matmul(encoder->text_projection)));
  EXPECT_TRUE(torch::allclose(out[1], features[1][5].matmul(encoder->text_projection)));
  EXPECT_TRUE(
      torch::allclose(encoder->encode_text(ids), out));  // CLIP's argmax rule finds the same index
  // Causal: tokens after EOT do not change the feature; tokens before it do.
  torch::Tensor after = ids.clone();
  after[0][5] = 11;
  EXPECT_TRUE(torch::allclose(encoder(after, eot)[0], out[0]));
  torch::Tensor before = ids.clone();
  before[0][1] = 11;
  EXPECT_FALSE(torch::allclose(encoder(before, eot)[0], out[0]));
  EXPECT_FALSE(out.requires_grad());  // frozen by default
}

TEST(ClipTextEncoder, TrainableEncoderPassesGradients) {
  TextEncoderConfig c = tiny_text();
  c.trainable = true;
  ClipTextEncoder encoder(c);
  const torch::Tensor ids = torch::tensor({{48, 5, 49, 0, 0, 0, 0, 0}}, torch::kLong);
  encoder->encode_text(ids).sum().backward();
  EXPECT_GT(encoder->token_embedding->weight.grad().abs().max().item<float>(), 0.0f);
}

TEST(ClipTextEncoder, TokenizerContextsBecomeABatch) {
  std::vector<text::ClipContext> contexts(2);
  contexts[0].ids[0] = 49406;
  contexts[0].ids[1] = 320;
  contexts[0].ids[2] = 49407;
  contexts[0].length = 3;
  contexts[0].eot_index = 2;
  contexts[1].ids[0] = 49406;
  contexts[1].ids[1] = 49407;
  contexts[1].length = 2;
  contexts[1].eot_index = 1;
  const ClipBatch batch = clip_batch(contexts);
  ASSERT_EQ(batch.ids.sizes(), torch::IntArrayRef({2, 77}));
  EXPECT_EQ(batch.ids[0][1].item<int64_t>(), 320);
  EXPECT_EQ(batch.ids[0][3].item<int64_t>(), 0);
  EXPECT_TRUE(torch::equal(batch.eot_index, torch::tensor({2, 1}, torch::kLong)));
  EXPECT_TRUE(torch::equal(batch.eot_index, batch.ids.argmax(-1)));
}

// Writes `source`'s parameters into a TorchScript module tree named as a Python export would
// (submodules per dotted component) and saves it.
void save_as_torchscript(ClipTextEncoder& source, const std::string& prefix,
                         const std::string& path) {
  torch::jit::Module root("__torch__.fixture.ClipText");
  std::map<std::string, torch::jit::Module> modules;
  int next_type = 0;
  for (const auto& p : source->named_parameters(true)) {
    const std::string name = prefix + p.key();
    torch::jit::Module parent = root;
    std::string path_so_far;
    size_t start = 0;
    for (size_t dot = name.find('.'); dot != std::string::npos; dot = name.find('.', start)) {
      const std::string part = name.substr(start, dot - start);
      path_so_far += part + ".";
      auto it = modules.find(path_so_far);
      if (it == modules.end()) {
        torch::jit::Module child("__torch__.fixture.M" + std::to_string(next_type++));
        parent.register_module(part, child);
        it = modules.emplace(path_so_far, child).first;
      }
      parent = it->second;
      start = dot + 1;
    }
    parent.register_parameter(name.substr(start), p.value().detach().clone(), false);
  }
  root.save(path);
}

TEST(ClipTextEncoder, LoadsWeightsByClipNamesFromTorchScript) {
  torch::manual_seed(1);
  ClipTextEncoder source(tiny_text());
  const std::string path = test_support::scratch_path("clip_text.pt");
  save_as_torchscript(source, "text.", path);
  torch::manual_seed(2);
  ClipTextEncoder target(tiny_text());
  const torch::Tensor ids = torch::tensor({{48, 5, 7, 49, 0, 0, 0, 0}}, torch::kLong);
  EXPECT_FALSE(torch::allclose(target->encode_text(ids), source->encode_text(ids)));
  const Status status = load_clip_text_torchscript(target, path);
  ASSERT_TRUE(status.is_ok()) << status.message();
  EXPECT_TRUE(torch::equal(target->encode_text(ids), source->encode_text(ids)));
  std::remove(path.c_str());
}

TEST(ClipTextEncoder, TorchScriptWithOtherShapesIsRejectedNamingTheParameter) {
  TextEncoderConfig wider = tiny_text();
  wider.output_dim = 7;
  ClipTextEncoder source(wider);
  const std::string path = test_support::scratch_path("clip_wide.pt");
  save_as_torchscript(source, "", path);
  ClipTextEncoder target(tiny_text());
  const torch::Tensor before = target->text_projection.clone();
  const Status status = load_clip_text_torchscript(target, path);
  ASSERT_FALSE(status.is_ok());
  EXPECT_NE(std::string(status.message()).find("text_projection"), std::string::npos);
  EXPECT_TRUE(torch::equal(target->text_projection, before));  // nothing copied
  std::remove(path.c_str());
  EXPECT_FALSE(load_clip_text_torchscript(target, path).is_ok());  // missing file
}

}  // namespace
}  // namespace t2mx::models
