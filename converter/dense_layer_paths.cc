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

std::vector<std::string> decoder_conv_paths(const vq::DecoderModel& decoder,
                                            const std::string& modality) {
  using Kind = vq::DecoderOp::Kind;
  const std::string path = "modalities." + modality + ".decoder";
  std::vector<std::string> out(decoder.convs().size());
  const auto name = [&](int conv, const std::string& what) {
    if (conv >= 0 && conv < static_cast<int>(out.size()))
      out[static_cast<std::size_t>(conv)] = what;
  };
  int stage = -1, block = 0;
  bool new_stage = true, after_upsample = false, seen_in = false;
  std::vector<int> tail;  // convs after the last stage: conv_mid, conv_out
  for (const vq::DecoderOp& op : decoder.ops()) {
    if (op.kind == Kind::kResBlock) {
      if (new_stage) {
        ++stage;
        block = 0;
        new_stage = false;
      }
      const std::string r =
          path + ".stages." + std::to_string(stage) + ".res_blocks." + std::to_string(block++);
      name(op.conv, r + ".conv1");
      name(op.conv2, r + ".conv2");
      tail.clear();
    } else if (op.kind == Kind::kUpsample2) {
      after_upsample = true;
    } else if (op.kind == Kind::kConv) {
      if (!seen_in) {
        name(op.conv, path + ".conv_in");
        seen_in = true;
      } else if (after_upsample) {
        name(op.conv, path + ".stages." + std::to_string(stage) + ".conv");
        after_upsample = false;
        new_stage = true;
      } else {
        tail.push_back(op.conv);
      }
    }
  }
  if (tail.size() == 2) {
    name(tail[0], path + ".conv_mid");
    name(tail[1], path + ".conv_out");
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].empty()) out[i] = path + ".convs." + std::to_string(i);  // an unknown layout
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
