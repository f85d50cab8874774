// Seeded random model of every module, for the quick start and the tests. Weights are
// uniform in +-1/sqrt(fan_in); static activation scales are placeholders (no calibration).
#include "converter/model_writer/example_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "converter/model_writer/model_serializer.h"
#include "converter/model_writer/tensor_builders.h"
#include "runtime/model/model_version.h"

namespace t2mx::converter {
namespace {

// splitmix64: the same numbers on every platform and standard library.
class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  // Uniform in [lo, hi).
  float uniform(float lo, float hi) {
    return lo + (hi - lo) * static_cast<float>((next() >> 40) * (1.0 / 16777216.0));
  }
  std::vector<float> uniform_vector(std::size_t n, float bound) {
    std::vector<float> v(n);
    for (float& x : v) x = uniform(-bound, bound);
    return v;
  }

 private:
  std::uint64_t state_;
};

class ExampleBuilder {
 public:
  ExampleBuilder(const ExampleConfig& c, std::uint64_t seed) : c_(c), rng_(seed) {}

  std::unique_ptr<fb::LinearT> linear(std::uint32_t out, std::uint32_t in, bool bias,
                                      const LayerQuantization& q) {
    float bound = 1.0f / std::sqrt(static_cast<float>(in));
    auto w = rng_.uniform_vector(static_cast<std::size_t>(out) * in, bound);
    std::vector<float> b = bias ? rng_.uniform_vector(out, bound) : std::vector<float>();
    return make_linear(w, out, in, b, q);
  }
  std::unique_ptr<fb::Conv1dT> conv(std::uint32_t out, std::uint32_t in, std::uint32_t kernel,
                                    std::uint32_t dilation, const LayerQuantization& q) {
    float bound = 1.0f / std::sqrt(static_cast<float>(in * kernel));
    auto w = rng_.uniform_vector(static_cast<std::size_t>(out) * in * kernel, bound);
    auto b = rng_.uniform_vector(out, bound);
    return make_conv1d(w, out, in, kernel, b, dilation, dilation * (kernel - 1) / 2, q);
  }
  std::unique_ptr<fb::LayerNormT> layer_norm(std::uint32_t dim) {
    std::vector<float> w(dim), b(dim);
    for (auto& x : w) x = rng_.uniform(0.9f, 1.1f);
    for (auto& x : b) x = rng_.uniform(-0.05f, 0.05f);
    return make_layer_norm(w, b);
  }
  // Placeholder static scales (what calibration would measure), varied per layer.
  LayerQuantization static_q() {
    return int8_static_layer(rng_.uniform(0.01f, 0.1f), 0, rng_.uniform(0.01f, 0.1f), 0);
  }

  std::unique_ptr<fb::TransformerBlockT> block(std::uint32_t width, std::uint32_t ff) {
    auto b = std::make_unique<fb::TransformerBlockT>();
    b->ln1 = layer_norm(width);
    b->attn = std::make_unique<fb::AttentionT>();
    b->attn->query = linear(width, width, true, static_q());
    b->attn->key = linear(width, width, true, static_q());
    b->attn->value = linear(width, width, true, static_q());
    b->attn->out = linear(width, width, true, int8_dynamic_layer());
    b->ln2 = layer_norm(width);
    b->mlp = std::make_unique<fb::MlpT>();
    b->mlp->fc = linear(ff, width, true, static_q());
    b->mlp->proj = linear(width, ff, true, int8_dynamic_layer());
    return b;
  }

  std::unique_ptr<fb::TextEncoderT> text_encoder() {
    auto t = std::make_unique<fb::TextEncoderT>();
    t->tokenizer = tokenizer();
    t->vocab_size = static_cast<std::uint32_t>(t->tokenizer->vocab.size());
    t->context_length = 77;
    t->width = c_.text_width;
    t->num_heads = c_.text_heads;
    t->ff_dim = 4 * c_.text_width;
    t->activation = fb::Activation::QUICK_GELU;
    t->embed_dim = c_.text_embed_dim;
    t->token_embedding = std::make_unique<fb::TensorT>(quantize_per_channel(
        rng_.uniform_vector(static_cast<std::size_t>(t->vocab_size) * t->width, 0.1f),
        {t->vocab_size, t->width}, 0));
    t->positional_embedding = std::make_unique<fb::TensorT>(fp16_tensor(
        rng_.uniform_vector(static_cast<std::size_t>(t->context_length) * t->width, 0.01f),
        {t->context_length, t->width}));
    for (std::uint32_t i = 0; i < c_.text_layers; ++i)
      t->blocks.push_back(block(t->width, t->ff_dim));
    t->ln_final = layer_norm(t->width);
    t->text_projection = linear(t->embed_dim, t->width, false, float_layer(fb::DType::FP16));
    return t;
  }

  std::unique_ptr<fb::GptT> gpt() {
    auto g = std::make_unique<fb::GptT>();
    const std::uint32_t e = c_.gpt_embed_dim;
    g->embed_dim = e;
    g->num_heads = c_.gpt_heads;
    g->ff_dim = 4 * e;
    g->activation = fb::Activation::GELU;
    g->block_size = c_.max_tokens + 1;
    g->positional_encoding = fb::PositionalEncoding::SINUSOIDAL;
    g->cond_dim = c_.text_embed_dim;
    g->cond_projection = linear(e, c_.text_embed_dim, true, float_layer(fb::DType::FP32));
    g->body_token_input = fb::BodyTokenInput::CODEBOOK_PROJECTION;
    g->code_projection = linear(e, c_.code_dim, true, int8_dynamic_layer());
    g->end_embedding =
        std::make_unique<fb::TensorT>(float_tensor(rng_.uniform_vector(e, 0.1f), {e}));
    g->pad_embedding =
        std::make_unique<fb::TensorT>(float_tensor(rng_.uniform_vector(e, 0.1f), {e}));
    for (std::uint32_t i = 0; i < c_.gpt_base_layers; ++i)
      g->base_blocks.push_back(block(e, g->ff_dim));
    const std::pair<const char*, fb::ModalityKind> branches[] = {{"body", fb::ModalityKind::BODY},
                                                                 {"hand", fb::ModalityKind::HAND},
                                                                 {"face", fb::ModalityKind::FACE}};
    for (const auto& [name, kind] : branches) {
      auto b = std::make_unique<fb::GptBranchT>();
      b->name = name;
      b->modality = kind;
      for (std::uint32_t i = 0; i < c_.gpt_branch_layers; ++i)
        b->blocks.push_back(block(e, g->ff_dim));
      b->ln_f = layer_norm(e);
      b->head = linear(c_.codebook_size + 1, e, false, int8_dynamic_layer());
      g->branches.push_back(std::move(b));
    }
    return g;
  }

  std::unique_ptr<fb::ModalityT> modality(fb::ModalityKind kind) {
    auto m = std::make_unique<fb::ModalityT>();
    m->kind = kind;
    std::vector<std::pair<const char*, std::uint32_t>> segments;
    switch (kind) {
      case fb::ModalityKind::BODY:
        segments = {{"root", 4},
                    {"positions", 63},
                    {"velocities", 63},
                    {"rotations_6d", 126},
                    {"foot_contacts", 4}};
        break;
      case fb::ModalityKind::HAND:
        segments = {{"left_hand_6d", 90}, {"right_hand_6d", 90}};
        break;
      case fb::ModalityKind::FACE:
        segments = {{"jaw_6d", 6}, {"expression", 50}};
        break;
    }
    std::uint32_t offset = 0;
    for (const auto& [name, length] : segments) {
      auto s = std::make_unique<fb::FeatureSegmentT>();
      s->name = name;
      s->offset = offset;
      s->length = length;
      offset += length;
      m->segments.push_back(std::move(s));
    }
    m->feature_dim = offset;
    std::vector<float> mean = rng_.uniform_vector(offset, 0.5f), stdev(offset);
    for (auto& x : stdev) x = rng_.uniform(0.1f, 1.5f);
    m->mean = std::make_unique<fb::TensorT>(float_tensor(mean, {offset}));
    m->std = std::make_unique<fb::TensorT>(float_tensor(stdev, {offset}));
    m->codebook_size = c_.codebook_size;
    m->code_dim = c_.code_dim;
    m->codebook = std::make_unique<fb::TensorT>(float_tensor(
        rng_.uniform_vector(static_cast<std::size_t>(c_.codebook_size) * c_.code_dim, 1.0f),
        {c_.codebook_size, c_.code_dim}));
    auto d = std::make_unique<fb::VqDecoderT>();
    const std::uint32_t w = c_.decoder_width;
    d->width = w;
    d->down_t = c_.down_t;
    d->depth = c_.depth;
    for (std::uint32_t i = 0; i < c_.depth; ++i)
      d->dilations.push_back(static_cast<std::uint32_t>(std::pow(3.0, c_.depth - 1 - i)));
    d->padding_mode = fb::PaddingMode::SYMMETRIC;
    d->lookahead_frames = 0;
    d->conv_in = conv(w, c_.code_dim, 3, 1, static_q());
    for (std::uint32_t s = 0; s < c_.down_t; ++s) {
      auto stage = std::make_unique<fb::UpStageT>();
      for (std::uint32_t dil : d->dilations) {
        auto r = std::make_unique<fb::ResBlockT>();
        r->conv1 = conv(w, w, 3, dil, static_q());
        r->conv2 = conv(w, w, 1, 1, static_q());
        stage->res_blocks.push_back(std::move(r));
      }
      stage->conv = conv(w, w, 3, 1, static_q());
      d->stages.push_back(std::move(stage));
    }
    d->conv_mid = conv(w, w, 3, 1, static_q());
    d->conv_out = conv(m->feature_dim, w, 3, 1, float_layer(fb::DType::FP32));
    m->decoder = std::move(d);
    return m;
  }

  // A real CLIP-layout vocabulary: 256 byte symbols, the same with "</w>", merges learned by
  // BPE on a small motion-description corpus, then SOT and EOT.
  std::unique_ptr<fb::TokenizerT> tokenizer() {
    auto t = std::make_unique<fb::TokenizerT>();
    for (std::uint32_t i = 0; i < 256; ++i) t->vocab.push_back(clip_byte_symbol(i));
    for (std::uint32_t i = 0; i < 256; ++i) t->vocab.push_back(clip_byte_symbol(i) + "</w>");
    for (const auto& [left, right] : learn_merges(c_.text_merges)) {
      t->merges.push_back(left + " " + right);
      t->vocab.push_back(left + right);
    }
    t->vocab.push_back("<|startoftext|>");
    t->vocab.push_back("<|endoftext|>");
    t->sot_token = static_cast<std::uint32_t>(t->vocab.size() - 2);
    t->eot_token = static_cast<std::uint32_t>(t->vocab.size() - 1);
    t->lowercase = true;
    return t;
  }

  static std::vector<std::pair<std::string, std::string>> learn_merges(std::uint32_t count) {
    static const char* const kCorpus[] = {
        "a",      "person",    "walks",  "forward", "and",    "waves",    "the",     "right",
        "hand",   "then",      "turns",  "around",  "slowly", "jumps",    "up",      "down",
        "raises", "left",      "arm",    "smiles",  "while",  "walking",  "running", "sits",
        "on",     "chair",     "stands", "claps",   "hands",  "nods",     "head",    "opens",
        "mouth",  "kicks",     "with",   "foot",    "dances", "happily",  "steps",   "back",
        "looks",  "surprised", "points", "finger",  "at",     "something"};
    std::vector<std::vector<std::string>> words;
    for (const char* w : kCorpus) {
      std::vector<std::string> symbols;
      for (const char* p = w; *p != '\0'; ++p) symbols.emplace_back(1, *p);
      symbols.back() += "</w>";
      words.push_back(symbols);
    }
    std::vector<std::pair<std::string, std::string>> merges;
    while (merges.size() < count) {
      std::map<std::pair<std::string, std::string>, int> pair_counts;
      for (const auto& w : words)
        for (std::size_t i = 0; i + 1 < w.size(); ++i) ++pair_counts[{w[i], w[i + 1]}];
      if (pair_counts.empty()) break;
      // Most frequent pair; ties broken by the map's (lexicographic) order.
      auto best =
          std::max_element(pair_counts.begin(), pair_counts.end(),
                           [](const auto& a, const auto& b) { return a.second < b.second; });
      const auto pair = best->first;
      merges.push_back(pair);
      for (auto& w : words) {
        std::vector<std::string> merged;
        for (std::size_t i = 0; i < w.size(); ++i) {
          if (i + 1 < w.size() && w[i] == pair.first && w[i + 1] == pair.second) {
            merged.push_back(w[i] + w[i + 1]);
            ++i;
          } else {
            merged.push_back(w[i]);
          }
        }
        w = std::move(merged);
      }
    }
    return merges;
  }

 private:
  const ExampleConfig& c_;
  SeededRandom rng_;
};

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xc0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  } else {
    out += static_cast<char>(0xe0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
    out += static_cast<char>(0x80 | (cp & 0x3f));
  }
}

}  // namespace

std::string clip_byte_symbol(std::uint32_t index) {
  // bytes_to_unicode: printable bytes map to themselves, listed first in CLIP's order
  // ('!'..'~', 0xA1..0xAC, 0xAE..0xFF); the other 68 bytes map to 256, 257, ... in byte order.
  std::vector<std::uint32_t> code_points;
  std::vector<bool> printable(256, false);
  for (std::uint32_t b = '!'; b <= '~'; ++b) printable[b] = true;
  for (std::uint32_t b = 0xa1; b <= 0xac; ++b) printable[b] = true;
  for (std::uint32_t b = 0xae; b <= 0xff; ++b) printable[b] = true;
  for (std::uint32_t b = 0; b < 256; ++b)
    if (printable[b]) code_points.push_back(b);
  std::uint32_t n = 0;
  for (std::uint32_t b = 0; b < 256; ++b)
    if (!printable[b]) code_points.push_back(256 + n++);
  std::string s;
  append_utf8(s, code_points.at(index));
  return s;
}

ExampleConfig example_config(const std::string& name) {
  ExampleConfig c;
  c.name = name;
  c.down_t = 2;
  c.depth = 3;
  c.max_tokens = 128;
  if (name == "tiny") {
    c.text_width = 32, c.text_layers = 2, c.text_heads = 2, c.text_embed_dim = 32;
    c.text_merges = 40;
    c.gpt_embed_dim = 32, c.gpt_heads = 2, c.gpt_base_layers = 2, c.gpt_branch_layers = 1;
    c.codebook_size = 32, c.code_dim = 16, c.decoder_width = 32;
  } else if (name == "small") {
    c.text_width = 128, c.text_layers = 4, c.text_heads = 4, c.text_embed_dim = 128;
    c.text_merges = 150;
    c.gpt_embed_dim = 256, c.gpt_heads = 8, c.gpt_base_layers = 4, c.gpt_branch_layers = 2;
    c.codebook_size = 512, c.code_dim = 128, c.decoder_width = 128;
  } else {
    throw std::invalid_argument("unknown example config '" + name + "' (tiny or small)");
  }
  return c;
}

std::unique_ptr<fb::ModelT> make_example_model(const ExampleConfig& config, std::uint64_t seed) {
  ExampleBuilder b(config, seed);
  auto m = std::make_unique<fb::ModelT>();
  m->version = current_schema_version();
  m->provenance = std::make_unique<fb::ProvenanceT>();
  auto& p = *m->provenance;
  p.converter_version = model::t2mx_version_string();
  p.description = "seeded random weights (t2mx-convert example --config " + config.name +
                  " --seed " + std::to_string(seed) + "); not a trained model";
  p.seed = seed;
  p.random_weights = true;
  p.created_unix_s = 0;
  p.quantization = std::make_unique<fb::QuantizationSettingsT>();
  p.quantization->weights =
      "int8 symmetric per output channel (fp32 scales); text projection fp16, condition "
      "projection and decoder output conv fp32";
  p.quantization->activations =
      "attention q/k/v, MLP fc and decoder convs: static per tensor; attention out, MLP proj, "
      "code projection and heads: dynamic per row";
  p.quantization->calibration = "none: static scales are random placeholders";
  m->fps = 30;
  m->downsampling = 1u << config.down_t;
  m->max_tokens = config.max_tokens;
  m->end_token = config.codebook_size;
  m->pad_token = config.codebook_size + 1;
  m->text_encoder = b.text_encoder();
  m->gpt = b.gpt();
  for (auto kind : {fb::ModalityKind::BODY, fb::ModalityKind::HAND, fb::ModalityKind::FACE})
    m->modalities.push_back(b.modality(kind));
  return m;
}

}  // namespace t2mx::converter
