// A trained run folder -> FloatModel (see run_reader.h). One LibTorch translation unit.
#include "converter/torch_import/run_reader.h"

#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <torch/script.h>
#include <torch/torch.h>

#include "platform/file_digest.h"
#include "runtime/export/npy.h"
#include "runtime/rig/rig.h"
#include "runtime/text/clip_vocabulary_file.h"
#include "training/data/synth/standin_skeleton.h"
#include "training/models/gpt.h"
#include "training/models/model_config.h"
#include "training/models/text_encoder.h"
#include "training/models/vq_vae.h"
#include "training/train/checkpoint.h"
#include "training/train/feature_normalizer.h"

namespace t2mx::converter {
namespace {

namespace fs = std::filesystem;
using models::Modality;

// Every parameter and buffer of a module by its dotted name, with the file they came from.
class TensorTable {
 public:
  TensorTable(const torch::nn::Module& module, std::string file) : file_(std::move(file)) {
    for (const auto& p : module.named_parameters(true)) tensors_[p.key()] = p.value();
    for (const auto& b : module.named_buffers(true)) tensors_[b.key()] = b.value();
  }
  TensorTable(std::map<std::string, torch::Tensor> tensors, std::string file)
      : file_(std::move(file)), tensors_(std::move(tensors)) {}

  // `name` with exactly `shape`, as fp32 values in row-major order.
  Result<std::vector<float>> take(const std::string& name,
                                  const std::vector<std::int64_t>& shape) const {
    T2MX_ASSIGN_OR_RETURN(torch::Tensor t, get(name, shape));
    t = t.to(torch::kFloat).contiguous();
    std::vector<float> values(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (!std::isfinite(values[i])) {
        return Status::error(StatusCode::kInvalidFile, "%s: tensor '%s' value %zu is %s",
                             file_.c_str(), name.c_str(), i,
                             std::isnan(values[i]) ? "NaN" : "infinite");
      }
    }
    return values;
  }
  Result<torch::Tensor> get(const std::string& name, const std::vector<std::int64_t>& shape) const {
    auto it = tensors_.find(name);
    if (it == tensors_.end()) {
      return Status::error(StatusCode::kInvalidFile, "%s: tensor '%s' is missing", file_.c_str(),
                           name.c_str());
    }
    if (it->second.sizes().vec() != shape) {
      return Status::error(StatusCode::kInvalidFile, "%s: tensor '%s' has shape %s, expected %s",
                           file_.c_str(), name.c_str(), c10::str(it->second.sizes()).c_str(),
                           c10::str(c10::IntArrayRef(shape)).c_str());
    }
    return it->second.detach();
  }
  bool has(const std::string& name) const { return tensors_.count(name) != 0; }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, torch::Tensor> tensors_;
};

Result<FloatLinear> take_linear(const TensorTable& t, const std::string& prefix, std::int64_t out,
                                std::int64_t in, bool bias) {
  FloatLinear l;
  l.out = static_cast<std::uint32_t>(out);
  l.in = static_cast<std::uint32_t>(in);
  T2MX_ASSIGN_OR_RETURN(l.weight, t.take(prefix + ".weight", {out, in}));
  if (bias) {
    T2MX_ASSIGN_OR_RETURN(l.bias, t.take(prefix + ".bias", {out}));
  }
  return l;
}

Result<FloatLayerNorm> take_layer_norm(const TensorTable& t, const std::string& prefix,
                                       std::int64_t dim) {
  FloatLayerNorm ln;  // LibTorch's and PyTorch's default epsilon, 1e-5, as both trainers use
  T2MX_ASSIGN_OR_RETURN(ln.weight, t.take(prefix + ".weight", {dim}));
  T2MX_ASSIGN_OR_RETURN(ln.bias, t.take(prefix + ".bias", {dim}));
  return ln;
}

Result<FloatConv1d> take_conv(const TensorTable& t, const std::string& prefix, std::int64_t out,
                              std::int64_t in, std::int64_t kernel, std::uint32_t dilation) {
  FloatConv1d c;
  c.out = static_cast<std::uint32_t>(out);
  c.in = static_cast<std::uint32_t>(in);
  c.kernel = static_cast<std::uint32_t>(kernel);
  c.dilation = dilation;
  T2MX_ASSIGN_OR_RETURN(c.weight, t.take(prefix + ".weight", {out, in, kernel}));
  T2MX_ASSIGN_OR_RETURN(c.bias, t.take(prefix + ".bias", {out}));
  return c;
}

// T2M-GPT's block (ours mirrors its names): ln1, attn.{query,key,value,proj}, ln2, mlp.{0,2}.
Result<FloatBlock> take_gpt_block(const TensorTable& t, const std::string& prefix, std::int64_t e,
                                  std::int64_t ff) {
  FloatBlock b;
  T2MX_ASSIGN_OR_RETURN(b.ln1, take_layer_norm(t, prefix + ".ln1", e));
  T2MX_ASSIGN_OR_RETURN(b.query, take_linear(t, prefix + ".attn.query", e, e, true));
  T2MX_ASSIGN_OR_RETURN(b.key, take_linear(t, prefix + ".attn.key", e, e, true));
  T2MX_ASSIGN_OR_RETURN(b.value, take_linear(t, prefix + ".attn.value", e, e, true));
  T2MX_ASSIGN_OR_RETURN(b.out, take_linear(t, prefix + ".attn.proj", e, e, true));
  T2MX_ASSIGN_OR_RETURN(b.ln2, take_layer_norm(t, prefix + ".ln2", e));
  T2MX_ASSIGN_OR_RETURN(b.fc, take_linear(t, prefix + ".mlp.0", ff, e, true));
  T2MX_ASSIGN_OR_RETURN(b.proj, take_linear(t, prefix + ".mlp.2", e, ff, true));
  return b;
}

// CLIP's block: ln_1, attn.in_proj_{weight,bias} (query, key, value rows), attn.out_proj, ln_2,
// mlp.c_fc, mlp.c_proj.
Result<FloatBlock> take_clip_block(const TensorTable& t, const std::string& prefix,
                                   std::int64_t w) {
  FloatBlock b;
  T2MX_ASSIGN_OR_RETURN(b.ln1, take_layer_norm(t, prefix + ".ln_1", w));
  T2MX_ASSIGN_OR_RETURN(const std::vector<float> in_w,
                        t.take(prefix + ".attn.in_proj_weight", {3 * w, w}));
  T2MX_ASSIGN_OR_RETURN(const std::vector<float> in_b,
                        t.take(prefix + ".attn.in_proj_bias", {3 * w}));
  FloatLinear* parts[3] = {&b.query, &b.key, &b.value};
  const std::size_t rows = static_cast<std::size_t>(w);
  for (std::size_t p = 0; p < 3; ++p) {
    parts[p]->out = parts[p]->in = static_cast<std::uint32_t>(w);
    parts[p]->weight.assign(in_w.begin() + p * rows * rows, in_w.begin() + (p + 1) * rows * rows);
    parts[p]->bias.assign(in_b.begin() + p * rows, in_b.begin() + (p + 1) * rows);
  }
  T2MX_ASSIGN_OR_RETURN(b.out, take_linear(t, prefix + ".attn.out_proj", w, w, true));
  T2MX_ASSIGN_OR_RETURN(b.ln2, take_layer_norm(t, prefix + ".ln_2", w));
  T2MX_ASSIGN_OR_RETURN(b.fc, take_linear(t, prefix + ".mlp.c_fc", 4 * w, w, true));
  T2MX_ASSIGN_OR_RETURN(b.proj, take_linear(t, prefix + ".mlp.c_proj", w, 4 * w, true));
  return b;
}

Result<models::ModelConfig> config_of(const std::string& path) {
  T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(path));
  Result<models::ModelConfig> config = models::config_from_text(meta.config_text);
  if (!config.ok()) return config.status().with_context("%s: its config", path.c_str());
  return config;
}

// The keys of an expert's architecture: the GPT was trained on tokens of an expert with these.
std::string expert_architecture(const models::VqConfig& v) {
  std::ostringstream s;
  s << "input_dim=" << v.input_dim << " width=" << v.width << " code_dim=" << v.code_dim
    << " codebook_size=" << v.codebook_size << " down_t=" << v.down_t << " depth=" << v.depth
    << " dilation_growth=" << v.dilation_growth << " padding=" << static_cast<int>(v.padding)
    << " causal_right_pad=" << v.causal_right_pad;
  return s.str();
}

// T2M-GPT's dilation order, as vq_vae.cc builds it: growth^(depth-1), ..., 1.
std::vector<std::uint32_t> dilations_of(const models::VqConfig& c) {
  std::vector<std::uint32_t> d(static_cast<std::size_t>(c.depth), 1);
  std::uint32_t dilation = 1;
  for (int i = 0; i < c.depth; ++i) {
    d[static_cast<std::size_t>(c.depth - 1 - i)] = dilation;
    dilation *= static_cast<std::uint32_t>(c.dilation_growth);
  }
  return d;
}

class RunReader {
 public:
  explicit RunReader(const RunReadOptions& o) : o_(o) {}
  Result<FloatModel> read();

 private:
  std::string path(const std::string& file) const { return (fs::path(o_.run_dir) / file).string(); }
  void progress(const std::string& step) const {
    if (o_.progress) o_.progress(step);
  }
  Result<std::string> require_file(const std::string& file, const char* writer) const {
    const std::string p = path(file);
    if (!fs::is_regular_file(p)) {
      return Status::error(StatusCode::kNotFound, "%s is missing (written by %s)", p.c_str(),
                           writer);
    }
    return p;
  }
  Status add_source(const std::string& role, const std::string& file_path) {
    T2MX_ASSIGN_OR_RETURN(const std::string hash, platform::sha256_of_file(file_path));
    model_.sources.push_back({role, file_path, hash});
    return Status::success();
  }
  Result<FloatModality> expert(Modality modality, const models::ModelConfig& gpt_config,
                               torch::Tensor* codebook_out);
  Result<std::pair<std::vector<float>, std::vector<float>>> imported_statistics(std::int64_t dim);
  Status gpt(const models::ModelConfig& config, const std::string& gpt_path,
             const torch::Tensor& body_codebook);
  Status text_from_run(const models::ModelConfig& config, const std::string& gpt_path);
  Status text_from_clip(const models::ModelConfig& config);
  Status text_tables(const TensorTable& t, const models::TextEncoderConfig& c);
  Status skeleton();

  const RunReadOptions& o_;
  FloatModel model_;
};

Result<std::pair<std::vector<float>, std::vector<float>>> RunReader::imported_statistics(
    std::int64_t dim) {
  std::pair<std::vector<float>, std::vector<float>> stats;
  std::vector<float>* out[2] = {&stats.first, &stats.second};
  const char* names[2] = {"body_mean.npy", "body_std.npy"};
  for (int i = 0; i < 2; ++i) {
    const std::string p = path(names[i]);
    if (!fs::is_regular_file(p)) {
      return Status::error(StatusCode::kNotFound,
                           "%s is missing: the body expert was imported without its statistics "
                           "(rerun t2mx-train import-t2mgpt with --mean Mean.npy --std Std.npy)",
                           p.c_str());
    }
    T2MX_ASSIGN_OR_RETURN(const exporter::NpyArray array, exporter::read_npy_file(p.c_str()));
    Result<std::vector<float>> values = array.to_float32();
    if (!values.ok()) return values.status().with_context("%s", p.c_str());
    if (static_cast<std::int64_t>(values->size()) != dim) {
      return Status::error(StatusCode::kInvalidFile, "%s: %zu values, the body expert has %lld",
                           p.c_str(), values->size(), static_cast<long long>(dim));
    }
    *out[i] = std::move(values).value();
    T2MX_RETURN_IF_ERROR(add_source(i == 0 ? "body_mean" : "body_std", p));
  }
  return stats;
}

Result<FloatModality> RunReader::expert(Modality modality, const models::ModelConfig& gpt_config,
                                        torch::Tensor* codebook_out) {
  const std::string name = models::modality_name(modality);
  const std::string stage = "vq_" + name;
  progress("reading " + stage + ".ckpt");
  T2MX_ASSIGN_OR_RETURN(
      const std::string file,
      require_file(stage + ".ckpt", ("t2mx-train vq --modality " + name).c_str()));
  T2MX_ASSIGN_OR_RETURN(const models::ModelConfig config, config_of(file));
  const models::VqConfig& v = config.vq(modality);
  if (expert_architecture(v) != expert_architecture(gpt_config.vq(modality))) {
    return Status::error(StatusCode::kInvalidFile,
                         "the %s expert's config disagrees with gpt.ckpt's, so the GPT was "
                         "trained on another expert: %s has (%s), gpt.ckpt (%s)",
                         name.c_str(), file.c_str(), expert_architecture(v).c_str(),
                         expert_architecture(gpt_config.vq(modality)).c_str());
  }
  if (config.fps != gpt_config.fps) {
    return Status::error(StatusCode::kInvalidFile, "%s: fps %g, gpt.ckpt says %g", file.c_str(),
                         config.fps, gpt_config.fps);
  }
  models::VqVae vq(v);
  train::FeatureNormalizer normalizer(v.input_dim);
  train::CheckpointParts parts;
  parts.modules = {{stage, vq.ptr().get()}};
  parts.torch_cpu_generator = false;
  // Trained experts carry their statistics as module norm_<modality>; an imported T2M-GPT
  // expert has them in body_mean.npy / body_std.npy beside it.
  Result<train::CheckpointMeta> with_norm = [&] {
    train::CheckpointParts both = parts;
    both.modules.emplace_back("norm_" + name, normalizer.ptr().get());
    return train::load_checkpoint(file, both, stage);
  }();
  bool has_norm = with_norm.ok();
  if (!has_norm) {
    Result<train::CheckpointMeta> plain = train::load_checkpoint(file, parts, stage);
    if (!plain.ok()) return plain.status();
  }
  T2MX_RETURN_IF_ERROR(add_source(stage, file));

  FloatModality m;
  m.kind = static_cast<fb::ModalityKind>(static_cast<int>(modality));
  m.feature_layout = v.input_dim == 263 && modality == Modality::kBody
                         ? fb::FeatureLayout::HUMANML3D_263
                         : fb::FeatureLayout::T2MX;
  m.feature_dim = static_cast<std::uint32_t>(v.input_dim);
  const TensorTable t(*vq, file);
  if (has_norm) {
    const TensorTable n(*normalizer, file + " (module norm_" + name + ")");
    T2MX_ASSIGN_OR_RETURN(m.mean, n.take("mean", {v.input_dim}));
    T2MX_ASSIGN_OR_RETURN(m.std, n.take("std", {v.input_dim}));
  } else if (modality == Modality::kBody) {
    T2MX_ASSIGN_OR_RETURN(auto stats, imported_statistics(v.input_dim));
    m.mean = std::move(stats.first);
    m.std = std::move(stats.second);
  } else {
    return with_norm.status();
  }
  m.codebook_size = static_cast<std::uint32_t>(v.codebook_size);
  m.code_dim = static_cast<std::uint32_t>(v.code_dim);
  T2MX_ASSIGN_OR_RETURN(*codebook_out, t.get("quantizer.codebook", {v.codebook_size, v.code_dim}));
  T2MX_ASSIGN_OR_RETURN(m.codebook, t.take("quantizer.codebook", {v.codebook_size, v.code_dim}));

  // The decoder, T2M-GPT's layout: model.0 conv_in, 1 ReLU, 2..1+down_t stages [Resnet1D,
  // Upsample, conv], 2+down_t conv_mid, 3+down_t ReLU, 4+down_t conv_out.
  FloatDecoder& d = m.decoder;
  d.width = static_cast<std::uint32_t>(v.width);
  d.down_t = static_cast<std::uint32_t>(v.down_t);
  d.depth = static_cast<std::uint32_t>(v.depth);
  d.dilations = dilations_of(v);
  d.padding_mode = v.padding == models::ConvPadding::kCausal ? fb::PaddingMode::CAUSAL
                                                             : fb::PaddingMode::SYMMETRIC;
  d.lookahead_frames = v.padding == models::ConvPadding::kCausal
                           ? static_cast<std::uint32_t>(v.causal_right_pad)
                           : 0;
  const std::int64_t w = v.width;
  T2MX_ASSIGN_OR_RETURN(d.conv_in, take_conv(t, "decoder.model.0", w, v.code_dim, 3, 1));
  for (int s = 0; s < v.down_t; ++s) {
    const std::string stage_prefix = "decoder.model." + std::to_string(2 + s);
    FloatUpStage up;
    for (int b = 0; b < v.depth; ++b) {
      const std::string block = stage_prefix + ".0.model." + std::to_string(b);
      T2MX_ASSIGN_OR_RETURN(FloatConv1d conv1, take_conv(t, block + ".conv1", w, w, 3,
                                                         d.dilations[static_cast<std::size_t>(b)]));
      T2MX_ASSIGN_OR_RETURN(FloatConv1d conv2, take_conv(t, block + ".conv2", w, w, 1, 1));
      up.conv1.push_back(std::move(conv1));
      up.conv2.push_back(std::move(conv2));
    }
    T2MX_ASSIGN_OR_RETURN(up.conv, take_conv(t, stage_prefix + ".2", w, w, 3, 1));
    d.stages.push_back(std::move(up));
  }
  T2MX_ASSIGN_OR_RETURN(d.conv_mid,
                        take_conv(t, "decoder.model." + std::to_string(2 + v.down_t), w, w, 3, 1));
  T2MX_ASSIGN_OR_RETURN(d.conv_out, take_conv(t, "decoder.model." + std::to_string(4 + v.down_t),
                                              v.input_dim, w, 3, 1));
  return m;
}

Status RunReader::gpt(const models::ModelConfig& config, const std::string& gpt_path,
                      const torch::Tensor& body_codebook) {
  progress("reading gpt.ckpt");
  const models::GptConfig& g = config.gpt;
  models::MultiIndexGpt module(g);
  train::CheckpointParts parts;
  parts.modules = {{"gpt", module.ptr().get()}};
  parts.torch_cpu_generator = false;
  T2MX_RETURN_IF_ERROR(train::load_checkpoint(gpt_path, parts, "gpt").status());
  const TensorTable t(*module, gpt_path);
  const std::int64_t e = g.embed_dim, ff = static_cast<std::int64_t>(g.ff_multiplier) * e;
  const std::int64_t k = g.codebook_size;
  FloatGpt& out = model_.gpt;
  out.embed_dim = static_cast<std::uint32_t>(e);
  out.num_heads = static_cast<std::uint32_t>(g.heads);
  out.ff_dim = static_cast<std::uint32_t>(ff);
  out.block_size = static_cast<std::uint32_t>(g.block_size);
  out.activation = fb::Activation::GELU;  // nn::GELU, exact erf (T2M-GPT's)
  T2MX_ASSIGN_OR_RETURN(out.cond_projection,
                        take_linear(t, "trans_base.cond_emb", e, g.condition_dim, true));

  // The runtime computes the sinusoidal table itself: what was trained must be that formula.
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor stored,
                        t.get("trans_base.pos_embed.embed", {g.block_size, 1, e}));
  const torch::Tensor formula =
      models::SinusoidalPosition(g.block_size, static_cast<int>(e))->embed;
  const double deviation = (stored - formula).abs().max().item<double>();
  if (!(deviation <= 1e-6)) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: tensor 'trans_base.pos_embed.embed' differs from the sinusoidal "
                         "formula by %g (the runtime computes the formula)",
                         gpt_path.c_str(), deviation);
  }

  if (g.plain_token_embedding) {
    T2MX_ASSIGN_OR_RETURN(out.token_embedding, t.take("trans_base.tok_emb.weight", {k + 2, e}));
  } else {
    // The paper's input: row t = code_proj(codebook[t]) for t < K, then the END and PAD vectors.
    // Folded here in double, in one fixed order, so the file never depends on LibTorch's threads.
    T2MX_ASSIGN_OR_RETURN(const torch::Tensor gpt_codebook,
                          t.get("trans_base.body_codebook", {k, g.code_dim}));
    if (!torch::equal(gpt_codebook.contiguous(), body_codebook.contiguous())) {
      const double diff = (gpt_codebook - body_codebook).abs().max().item<double>();
      return Status::error(StatusCode::kInvalidFile,
                           "%s: the GPT's body codebook (trans_base.body_codebook) is not the body "
                           "expert's (vq_body.ckpt quantizer.codebook; max difference %g): the "
                           "expert was retrained after the GPT",
                           gpt_path.c_str(), diff);
    }
    T2MX_ASSIGN_OR_RETURN(const std::vector<float> proj_w,
                          t.take("trans_base.code_proj.weight", {e, g.code_dim}));
    T2MX_ASSIGN_OR_RETURN(const std::vector<float> proj_b,
                          t.take("trans_base.code_proj.bias", {e}));
    T2MX_ASSIGN_OR_RETURN(const std::vector<float> special,
                          t.take("trans_base.special_emb", {2, e}));
    const torch::Tensor cb = gpt_codebook.to(torch::kFloat).contiguous();
    const float* codes = cb.data_ptr<float>();
    const std::size_t d = static_cast<std::size_t>(g.code_dim), E = static_cast<std::size_t>(e);
    out.token_embedding.assign(static_cast<std::size_t>(k + 2) * E, 0.0f);
    for (std::size_t row = 0; row < static_cast<std::size_t>(k); ++row) {
      for (std::size_t o = 0; o < E; ++o) {
        double acc = proj_b[o];
        for (std::size_t i = 0; i < d; ++i) {
          acc += static_cast<double>(proj_w[o * d + i]) * codes[row * d + i];
        }
        out.token_embedding[row * E + o] = static_cast<float>(acc);
      }
    }
    std::copy(special.begin(), special.end(),
              out.token_embedding.begin() + static_cast<std::ptrdiff_t>(k * e));
  }
  for (int i = 0; i < g.base_layers; ++i) {
    T2MX_ASSIGN_OR_RETURN(FloatBlock b,
                          take_gpt_block(t, "trans_base.blocks." + std::to_string(i), e, ff));
    out.base_blocks.push_back(std::move(b));
  }
  const std::tuple<const char*, const char*, fb::ModalityKind, bool> branches[] = {
      {"body", "trans_head", fb::ModalityKind::BODY, true},
      {"hand", "trans_head_hand", fb::ModalityKind::HAND, g.hand_branch},
      {"face", "trans_head_face", fb::ModalityKind::FACE, g.face_branch}};
  for (const auto& [name, prefix, kind, present] : branches) {
    if (!present) continue;
    FloatGptBranch b;
    b.name = name;
    b.modality = kind;
    for (int i = 0; i < g.branch_layers; ++i) {
      T2MX_ASSIGN_OR_RETURN(
          FloatBlock block,
          take_gpt_block(t, std::string(prefix) + ".blocks." + std::to_string(i), e, ff));
      b.blocks.push_back(std::move(block));
    }
    T2MX_ASSIGN_OR_RETURN(b.ln_f, take_layer_norm(t, std::string(prefix) + ".ln_f", e));
    T2MX_ASSIGN_OR_RETURN(b.head, take_linear(t, std::string(prefix) + ".head", k + 1, e, false));
    out.branches.push_back(std::move(b));
  }
  return add_source("gpt", gpt_path);
}

Status RunReader::text_tables(const TensorTable& t, const models::TextEncoderConfig& c) {
  FloatTextEncoder& out = model_.text;
  const std::int64_t w = c.width;
  out.context_length = static_cast<std::uint32_t>(c.context_length);
  out.width = static_cast<std::uint32_t>(w);
  out.num_heads = static_cast<std::uint32_t>(c.heads);
  out.ff_dim = static_cast<std::uint32_t>(4 * w);
  out.embed_dim = static_cast<std::uint32_t>(c.output_dim);
  out.activation = fb::Activation::QUICK_GELU;
  if (static_cast<std::int64_t>(out.vocab_size()) != c.vocab_size) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: the text encoder has %d token rows, but its merges give a "
                         "vocabulary of %u (512 + %zu merges + 2): another tokenizer",
                         t.file().c_str(), c.vocab_size, out.vocab_size(), out.merges.size());
  }
  T2MX_ASSIGN_OR_RETURN(out.token_embedding, t.take("token_embedding.weight", {c.vocab_size, w}));
  T2MX_ASSIGN_OR_RETURN(out.positional_embedding,
                        t.take("positional_embedding", {c.context_length, w}));
  for (int i = 0; i < c.layers; ++i) {
    T2MX_ASSIGN_OR_RETURN(FloatBlock b,
                          take_clip_block(t, "transformer.resblocks." + std::to_string(i), w));
    out.blocks.push_back(std::move(b));
  }
  T2MX_ASSIGN_OR_RETURN(out.ln_final, take_layer_norm(t, "ln_final", w));
  // CLIP's x @ text_projection ([width, embed]) is a Linear with the transposed weight.
  T2MX_ASSIGN_OR_RETURN(const torch::Tensor projection,
                        t.get("text_projection", {w, c.output_dim}));
  const torch::Tensor transposed = projection.t().to(torch::kFloat).contiguous();
  out.projection.out = static_cast<std::uint32_t>(c.output_dim);
  out.projection.in = static_cast<std::uint32_t>(w);
  out.projection.weight.assign(transposed.data_ptr<float>(),
                               transposed.data_ptr<float>() + transposed.numel());
  return Status::success();
}

Status RunReader::text_from_run(const models::ModelConfig& config, const std::string& gpt_path) {
  progress("reading the text encoder from gpt.ckpt");
  models::ClipTextEncoder text(config.text);
  train::CheckpointParts parts;
  parts.modules = {{"text", text.ptr().get()}};
  parts.torch_cpu_generator = false;
  T2MX_RETURN_IF_ERROR(train::load_checkpoint(gpt_path, parts, "gpt").status());
  return text_tables(TensorTable(*text, gpt_path + " (module text)"), config.text);
}

Status RunReader::text_from_clip(const models::ModelConfig& config) {
  progress("reading " + o_.clip_path);
  // Sizes from the export itself; heads by OpenAI CLIP's rule (width / 64), which the run's
  // config must agree with where it says something else.
  std::map<std::string, torch::Tensor> source;
  try {
    torch::jit::Module script = torch::jit::load(o_.clip_path);
    for (const auto& p : script.named_parameters(true)) {
      std::string name = p.name;
      for (const char* prefix : {"text.", "model."}) {
        if (name.rfind(prefix, 0) == 0) name = name.substr(std::strlen(prefix));
      }
      source[name] = p.value;
    }
  } catch (const c10::Error& e) {
    return Status::error(StatusCode::kInvalidFile, "%s: not a TorchScript file (%.120s)",
                         o_.clip_path.c_str(), e.what_without_backtrace());
  }
  const TensorTable t(source, o_.clip_path);
  auto dim = [&](const char* name, int axis) -> Result<std::int64_t> {
    auto it = source.find(name);
    if (it == source.end() || it->second.dim() <= axis) {
      return Status::error(StatusCode::kInvalidFile,
                           "%s: tensor '%s' is missing (not CLIP's text "
                           "tower?)",
                           o_.clip_path.c_str(), name);
    }
    return it->second.size(axis);
  };
  models::TextEncoderConfig c = config.text;
  T2MX_ASSIGN_OR_RETURN(const std::int64_t vocab, dim("token_embedding.weight", 0));
  T2MX_ASSIGN_OR_RETURN(const std::int64_t width, dim("token_embedding.weight", 1));
  T2MX_ASSIGN_OR_RETURN(const std::int64_t context, dim("positional_embedding", 0));
  T2MX_ASSIGN_OR_RETURN(const std::int64_t output, dim("text_projection", 1));
  int layers = 0;
  while (t.has("transformer.resblocks." + std::to_string(layers) + ".ln_1.weight")) ++layers;
  c.vocab_size = static_cast<int>(vocab);
  c.width = static_cast<int>(width);
  c.context_length = static_cast<int>(context);
  c.output_dim = static_cast<int>(output);
  c.layers = layers;
  c.heads = width % 64 == 0 ? static_cast<int>(width / 64) : config.text.heads;
  if (config.text.width == c.width) c.heads = config.text.heads;
  if (layers == 0 || c.heads <= 0 || c.width % c.heads != 0) {
    return Status::error(StatusCode::kInvalidFile,
                         "%s: no transformer.resblocks, or width %d "
                         "not divisible into heads",
                         o_.clip_path.c_str(), c.width);
  }
  if (c.output_dim != config.gpt.condition_dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: CLIP's output is %d wide, but the GPT was trained on %d-wide "
                         "conditions (gpt.condition_dim)",
                         o_.clip_path.c_str(), c.output_dim, config.gpt.condition_dim);
  }
  T2MX_RETURN_IF_ERROR(text_tables(t, c));
  return add_source("clip", o_.clip_path);
}

Status RunReader::skeleton() {
  motion::Skeleton s;
  if (o_.skeleton == "standin-design") {
    s = synth::standin_design_skeleton();
  } else {
    Result<rig::Rig> rig = rig::Rig::open(o_.skeleton.c_str());
    if (!rig.ok()) return rig.status().with_context("--skeleton");
    s = rig->rest_skeleton();
  }
  model_.canonical_rest_joints.assign(&s.rest_joints[0][0], &s.rest_joints[0][0] + 165);
  return Status::success();
}

Result<FloatModel> RunReader::read() {
  if (!fs::is_directory(o_.run_dir)) {
    return Status::error(StatusCode::kNotFound, "--run %s: not a folder", o_.run_dir.c_str());
  }
  T2MX_ASSIGN_OR_RETURN(const std::string gpt_path, require_file("gpt.ckpt", "t2mx-train gpt"));
  T2MX_ASSIGN_OR_RETURN(const models::ModelConfig config, config_of(gpt_path));
  T2MX_RETURN_IF_ERROR(models::validate_config(config).with_context("%s", gpt_path.c_str()));
  const std::string merges_path = o_.merges_path.empty() ? T2MX_CLIP_MERGES : o_.merges_path;
  T2MX_ASSIGN_OR_RETURN(model_.text.merges, text::read_clip_merges(merges_path.c_str()));
  // The run holds its text encoder when it was trained: with the GPT (text.trainable=1), or by
  // `t2mx-train text` and then kept frozen under the GPT (text.ckpt beside gpt.ckpt, e.g. a
  // `gpt --experts-from` run). Otherwise it is frozen CLIP, which is not in the run.
  const bool text_in_run = config.text.trainable || fs::is_regular_file(path("text.ckpt"));
  if (text_in_run && !o_.clip_path.empty()) {
    return Status::error(StatusCode::kInvalidArgument,
                         "--clip given, but %s holds the text encoder the GPT was trained with "
                         "(text.trainable=1, or text.ckpt in the run): it is used, not CLIP",
                         gpt_path.c_str());
  }
  if (!text_in_run && o_.clip_path.empty()) {
    return Status::error(
        StatusCode::kInvalidArgument,
        "the run's text encoder is frozen CLIP (text.trainable=0, no text.ckpt) "
        "and is not in the run: give --clip CLIP_TEXT.pt (training/models/text_encoder.h says "
        "how to export it)");
  }

  torch::Tensor body_codebook;
  std::vector<Modality> used = {Modality::kBody};
  if (config.gpt.hand_branch) used.push_back(Modality::kHand);
  if (config.gpt.face_branch) used.push_back(Modality::kFace);
  for (Modality modality : used) {
    torch::Tensor codebook;
    T2MX_ASSIGN_OR_RETURN(FloatModality m, expert(modality, config, &codebook));
    if (modality == Modality::kBody) body_codebook = codebook;
    model_.modalities.push_back(std::move(m));
  }
  T2MX_RETURN_IF_ERROR(gpt(config, gpt_path, body_codebook));
  if (text_in_run) {
    T2MX_RETURN_IF_ERROR(text_from_run(config, gpt_path));
  } else {
    T2MX_RETURN_IF_ERROR(text_from_clip(config));
  }
  T2MX_RETURN_IF_ERROR(add_source("tokenizer_merges", merges_path));
  T2MX_RETURN_IF_ERROR(skeleton());
  const int unit = 1 << config.body.down_t;
  model_.fps = static_cast<std::uint32_t>(std::lround(config.fps));
  model_.downsampling = static_cast<std::uint32_t>(unit);
  model_.max_tokens = static_cast<std::uint32_t>(config.gpt.block_size - 1);
  T2MX_ASSIGN_OR_RETURN(const train::CheckpointMeta meta, train::read_checkpoint_meta(gpt_path));
  model_.seed = meta.seed;
  model_.description = "t2mx-convert model of run '" + o_.run_dir + "' (config " + config.name +
                       ", gpt step " + std::to_string(meta.step) + ")";
  return std::move(model_);
}

}  // namespace

Result<FloatModel> read_run(const RunReadOptions& options) {
  if (options.threads > 0) torch::set_num_threads(options.threads);
  return RunReader(options).read();
}

}  // namespace t2mx::converter
