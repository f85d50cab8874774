// Seeded random model of every module, for the quick start, the tests and performance work.
// Weights are uniform in +-1/sqrt(fan_in) (PyTorch's default bound), layer norms near identity.
#include "converter/model_writer/example_model.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include "converter/model_writer/model_file_builder.h"
#include "runtime/text/clip_vocabulary_file.h"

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

  FloatLinear linear(std::uint32_t out, std::uint32_t in, bool bias) {
    const float bound = 1.0f / std::sqrt(static_cast<float>(in));
    FloatLinear l;
    l.out = out;
    l.in = in;
    l.weight = rng_.uniform_vector(static_cast<std::size_t>(out) * in, bound);
    if (bias) l.bias = rng_.uniform_vector(out, bound);
    return l;
  }
  FloatConv1d conv(std::uint32_t out, std::uint32_t in, std::uint32_t kernel,
                   std::uint32_t dilation) {
    const float bound = 1.0f / std::sqrt(static_cast<float>(in * kernel));
    FloatConv1d c;
    c.out = out;
    c.in = in;
    c.kernel = kernel;
    c.dilation = dilation;
    c.weight = rng_.uniform_vector(static_cast<std::size_t>(out) * in * kernel, bound);
    c.bias = rng_.uniform_vector(out, bound);
    return c;
  }
  FloatLayerNorm layer_norm(std::uint32_t dim) {
    FloatLayerNorm ln;
    ln.weight.resize(dim);
    ln.bias.resize(dim);
    for (auto& x : ln.weight) x = rng_.uniform(0.9f, 1.1f);
    for (auto& x : ln.bias) x = rng_.uniform(-0.05f, 0.05f);
    return ln;
  }
  FloatBlock block(std::uint32_t width, std::uint32_t ff) {
    FloatBlock b;
    b.ln1 = layer_norm(width);
    b.query = linear(width, width, true);
    b.key = linear(width, width, true);
    b.value = linear(width, width, true);
    b.out = linear(width, width, true);
    b.ln2 = layer_norm(width);
    b.fc = linear(ff, width, true);
    b.proj = linear(width, ff, true);
    return b;
  }

  FloatTextEncoder text_encoder(std::vector<std::string> merges) {
    FloatTextEncoder t;
    t.merges = std::move(merges);
    t.context_length = 77;
    t.width = c_.text_width;
    t.num_heads = c_.text_heads;
    t.ff_dim = 4 * c_.text_width;
    t.activation = fb::Activation::QUICK_GELU;
    t.embed_dim = c_.text_embed_dim;
    t.token_embedding =
        rng_.uniform_vector(static_cast<std::size_t>(t.vocab_size()) * t.width, 0.1f);
    t.positional_embedding =
        rng_.uniform_vector(static_cast<std::size_t>(t.context_length) * t.width, 0.01f);
    for (std::uint32_t i = 0; i < c_.text_layers; ++i) t.blocks.push_back(block(t.width, t.ff_dim));
    t.ln_final = layer_norm(t.width);
    t.projection = linear(t.embed_dim, t.width, false);
    return t;
  }

  FloatGpt gpt() {
    FloatGpt g;
    const std::uint32_t e = c_.gpt_embed_dim;
    g.embed_dim = e;
    g.num_heads = c_.gpt_heads;
    g.ff_dim = 4 * e;
    g.activation = fb::Activation::GELU;
    g.block_size = c_.max_tokens + 1;
    g.cond_projection = linear(e, c_.text_embed_dim, true);
    g.token_embedding =
        rng_.uniform_vector(static_cast<std::size_t>(c_.codebook_size + 2) * e, 0.1f);
    for (std::uint32_t i = 0; i < c_.gpt_base_layers; ++i) g.base_blocks.push_back(block(e, g.ff_dim));
    const std::pair<const char*, fb::ModalityKind> branches[] = {{"body", fb::ModalityKind::BODY},
                                                                 {"hand", fb::ModalityKind::HAND},
                                                                 {"face", fb::ModalityKind::FACE}};
    for (const auto& [name, kind] : branches) {
      FloatGptBranch b;
      b.name = name;
      b.modality = kind;
      for (std::uint32_t i = 0; i < c_.gpt_branch_layers; ++i) b.blocks.push_back(block(e, g.ff_dim));
      b.ln_f = layer_norm(e);
      b.head = linear(c_.codebook_size + 1, e, false);
      g.branches.push_back(std::move(b));
    }
    return g;
  }

  FloatModality modality(fb::ModalityKind kind) {
    FloatModality m;
    m.kind = kind;
    m.feature_layout = fb::FeatureLayout::T2MX;
    m.feature_dim = feature_dim_of(kind, m.feature_layout);
    m.mean = rng_.uniform_vector(m.feature_dim, 0.5f);
    m.std.resize(m.feature_dim);
    for (auto& x : m.std) x = rng_.uniform(0.1f, 1.5f);
    m.codebook_size = c_.codebook_size;
    m.code_dim = c_.code_dim;
    m.codebook = rng_.uniform_vector(static_cast<std::size_t>(c_.codebook_size) * c_.code_dim, 1.0f);
    FloatDecoder& d = m.decoder;
    const std::uint32_t w = c_.decoder_width;
    d.width = w;
    d.down_t = c_.down_t;
    d.depth = c_.depth;
    for (std::uint32_t i = 0; i < c_.depth; ++i)
      d.dilations.push_back(static_cast<std::uint32_t>(std::pow(3.0, c_.depth - 1 - i)));
    d.padding_mode = fb::PaddingMode::SYMMETRIC;
    d.conv_in = conv(w, c_.code_dim, 3, 1);
    for (std::uint32_t s = 0; s < c_.down_t; ++s) {
      FloatUpStage stage;
      for (std::uint32_t dil : d.dilations) {
        stage.conv1.push_back(conv(w, w, 3, dil));
        stage.conv2.push_back(conv(w, w, 1, 1));
      }
      stage.conv = conv(w, w, 3, 1);
      d.stages.push_back(std::move(stage));
    }
    d.conv_mid = conv(w, w, 3, 1);
    d.conv_out = conv(m.feature_dim, w, 3, 1);
    return m;
  }

  // Merges learned by BPE on a small motion-description corpus, in CLIP's byte alphabet (the
  // corpus is ASCII, which stands for itself), most frequent pair first.
  static std::vector<std::string> learn_merges(std::uint32_t count) {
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
    std::vector<std::string> merges;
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
      merges.push_back(pair.first + " " + pair.second);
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

}  // namespace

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
  } else if (name == "paper") {
    c.text_width = 512, c.text_layers = 12, c.text_heads = 8, c.text_embed_dim = 512;
    c.text_merges = 0;
    c.clip_merges_path = T2MX_CLIP_MERGES;
    c.gpt_embed_dim = 512, c.gpt_heads = 16, c.gpt_base_layers = 9, c.gpt_branch_layers = 9;
    c.codebook_size = 512, c.code_dim = 512, c.decoder_width = 512;
  } else {
    throw std::invalid_argument("unknown example config '" + name + "' (tiny, small or paper)");
  }
  return c;
}

Result<FloatModel> make_example_float_model(const ExampleConfig& config, std::uint64_t seed) {
  std::vector<std::string> merges;
  if (config.text_merges == 0) {
    Result<std::vector<std::string>> clip = text::read_clip_merges(config.clip_merges_path.c_str());
    if (!clip.ok()) return clip.status().with_context("CLIP merges for the '%s' example",
                                                      config.name.c_str());
    merges = std::move(clip).value();
  } else {
    merges = ExampleBuilder::learn_merges(config.text_merges);
  }
  ExampleBuilder b(config, seed);
  FloatModel m;
  m.description = "seeded random weights (t2mx-convert example --config " + config.name +
                  " --seed " + std::to_string(seed) + "); not a trained model";
  m.seed = seed;
  m.random_weights = true;
  m.fps = 30;
  m.downsampling = 1u << config.down_t;
  m.max_tokens = config.max_tokens;
  for (auto kind : {fb::ModalityKind::BODY, fb::ModalityKind::HAND, fb::ModalityKind::FACE})
    m.modalities.push_back(b.modality(kind));
  m.text = b.text_encoder(std::move(merges));
  m.gpt = b.gpt();
  return m;
}

std::unique_ptr<fb::ModelT> make_example_model(const ExampleConfig& config, std::uint64_t seed) {
  Result<FloatModel> source = make_example_float_model(config, seed);
  if (!source.ok()) throw std::runtime_error(source.status().message());
  Result<BuiltModel> built = build_model_file(*source, WriteOptions{});
  if (!built.ok()) throw std::runtime_error(built.status().message());
  return std::move(built->model);
}

}  // namespace t2mx::converter
