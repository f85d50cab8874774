#include "converter/dense_layer_paths.h"

namespace t2mx::converter {
namespace {

void add_block(const gpt::BlockLayers& b, const std::string& path,
               std::vector<NamedDenseLayer>* out) {
  out->push_back({path + ".attn.query", &b.query});
  out->push_back({path + ".attn.key", &b.key});
  out->push_back({path + ".attn.value", &b.value});
  out->push_back({path + ".attn.out", &b.out});
  out->push_back({path + ".mlp.fc", &b.fc});
  out->push_back({path + ".mlp.proj", &b.proj});
}

}  // namespace

std::vector<NamedDenseLayer> named_dense_layers(const gpt::GptModel& m) {
  std::vector<NamedDenseLayer> out;
  const gpt::TextEncoderLayers& text = m.text();
  for (std::size_t i = 0; i < text.blocks.size(); ++i) {
    add_block(text.blocks[i], "text_encoder.blocks." + std::to_string(i), &out);
  }
  out.push_back({"text_encoder.text_projection", &text.projection});
  out.push_back({"gpt.cond_projection", &m.cond_projection()});
  for (std::size_t i = 0; i < m.base_blocks().size(); ++i) {
    add_block(m.base_blocks()[i], "gpt.base_blocks." + std::to_string(i), &out);
  }
  for (const gpt::BranchLayers& b : m.branches()) {
    const std::string path = "gpt.branches." + b.name;
    for (std::size_t i = 0; i < b.blocks.size(); ++i) {
      add_block(b.blocks[i], path + ".blocks." + std::to_string(i), &out);
    }
    out.push_back({path + ".head", &b.head});
  }
  return out;
}

std::string input_group(const std::string& path) {
  for (const char* suffix : {".attn.query", ".attn.key", ".attn.value"}) {
    const std::string s = suffix;
    if (path.size() > s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0) {
      return path.substr(0, path.size() - s.size()) + ".attn.qkv";
    }
  }
  return path;
}

}  // namespace t2mx::converter
