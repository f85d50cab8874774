// FloatModel -> fb::ModelT: checks, int8 quantization and packing, provenance (see
// model_file_builder.h).
#include "converter/model_writer/model_file_builder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "converter/model_writer/model_serializer.h"
#include "converter/model_writer/tensor_builders.h"
#include "runtime/core/sha256.h"
#include "runtime/model/model_version.h"
#include "runtime/model/tensor_view.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/text/byte_alphabet.h"
#include "runtime/text/utf8.h"

namespace t2mx::converter {
namespace {

std::string indexed(const std::string& path, std::size_t i) {
  return path + "." + std::to_string(i);
}

Status bad(const std::string& path, const char* what) {
  return Status::error(StatusCode::kInvalidArgument, "%s: %s", path.c_str(), what);
}

// `values` has `expected` entries, all finite.
Status check_values(const std::vector<float>& values, std::size_t expected,
                    const std::string& path) {
  if (values.size() != expected) {
    return Status::error(StatusCode::kInvalidArgument, "%s: %zu values, expected %zu", path.c_str(),
                         values.size(), expected);
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      return Status::error(StatusCode::kInvalidArgument, "%s: value %zu is %s (not finite)",
                           path.c_str(), i, std::isnan(values[i]) ? "NaN" : "infinite");
    }
  }
  return Status::success();
}

class FileBuilder {
 public:
  FileBuilder(const FloatModel& m, const WriteOptions& o)
      : m_(m), o_(o), pattern_used_(o.keep_float.size(), false) {}

  Result<BuiltModel> build();

 private:
  // INT8 unless --fp32 or a --keep-float pattern says otherwise.
  fb::DType weight_dtype(const std::string& path) {
    if (o_.fp32) return fb::DType::FP32;
    for (std::size_t i = 0; i < o_.keep_float.size(); ++i) {
      if (glob_matches(o_.keep_float[i].pattern, path)) {
        pattern_used_[i] = true;
        return o_.keep_float[i].dtype;
      }
    }
    return fb::DType::INT8;
  }
  void record(const std::string& path, fb::DType dtype, std::size_t parameters) {
    layers_.push_back({path, dtype, static_cast<std::uint64_t>(parameters)});
  }
  // A linear or conv layer's quantization: float, or int8 with a static input where
  // static_inputs names it, dynamic per-row otherwise.
  LayerQuantization quantization(const std::string& path, fb::DType dtype) {
    layer_paths_.push_back(path);
    if (dtype != fb::DType::INT8) return float_layer(dtype);
    const auto found = o_.static_inputs.find(path);
    if (found == o_.static_inputs.end()) return int8_dynamic_layer();
    ++static_used_;
    return int8_static_layer(found->second.scale, found->second.zero_point, 0.0f, 0);
  }

  Result<std::unique_ptr<fb::LinearT>> linear(const FloatLinear& l, const std::string& path,
                                              std::uint32_t out, std::uint32_t in, bool bias_ok);
  Result<std::unique_ptr<fb::Conv1dT>> conv(const FloatConv1d& c, const std::string& path,
                                            std::uint32_t out, std::uint32_t in,
                                            std::uint32_t kernel, std::uint32_t dilation);
  Result<std::unique_ptr<fb::LayerNormT>> layer_norm(const FloatLayerNorm& ln,
                                                     const std::string& path, std::uint32_t dim);
  Result<std::unique_ptr<fb::TransformerBlockT>> block(const FloatBlock& b, const std::string& path,
                                                       std::uint32_t width, std::uint32_t ff);
  Result<std::unique_ptr<fb::TensorT>> table(const std::vector<float>& values, std::uint32_t rows,
                                             std::uint32_t width, const std::string& path);
  Result<std::unique_ptr<fb::TextEncoderT>> text_encoder();
  Result<std::unique_ptr<fb::GptT>> gpt(std::uint32_t codebook_size);
  Result<std::unique_ptr<fb::ModalityT>> modality(const FloatModality& f);
  std::unique_ptr<fb::ProvenanceT> provenance() const;

  const FloatModel& m_;
  const WriteOptions& o_;
  std::vector<bool> pattern_used_;
  std::vector<WrittenLayer> layers_;
  std::size_t static_used_ = 0;           // static_inputs entries applied to an int8 layer
  std::vector<std::string> layer_paths_;  // every linear and conv layer
};

Result<std::unique_ptr<fb::LinearT>> FileBuilder::linear(const FloatLinear& l,
                                                         const std::string& path, std::uint32_t out,
                                                         std::uint32_t in, bool bias_ok) {
  if (l.out != out || l.in != in) {
    return Status::error(StatusCode::kInvalidArgument, "%s: [%u, %u], expected [%u, %u]",
                         path.c_str(), l.out, l.in, out, in);
  }
  T2MX_RETURN_IF_ERROR(
      check_values(l.weight, static_cast<std::size_t>(out) * in, path + ".weight"));
  if (!l.bias.empty()) {
    if (!bias_ok) return bad(path + ".bias", "present, but this layer has no bias");
    T2MX_RETURN_IF_ERROR(check_values(l.bias, out, path + ".bias"));
  }
  const fb::DType dtype = weight_dtype(path);
  record(path, dtype, l.weight.size() + l.bias.size());
  return make_linear(l.weight, out, in, l.bias, quantization(path, dtype));
}

Result<std::unique_ptr<fb::Conv1dT>> FileBuilder::conv(const FloatConv1d& c,
                                                       const std::string& path, std::uint32_t out,
                                                       std::uint32_t in, std::uint32_t kernel,
                                                       std::uint32_t dilation) {
  if (c.out != out || c.in != in || c.kernel != kernel || c.dilation != dilation) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s: [%u, %u, %u] dilation %u, expected [%u, %u, %u] dilation %u",
                         path.c_str(), c.out, c.in, c.kernel, c.dilation, out, in, kernel,
                         dilation);
  }
  T2MX_RETURN_IF_ERROR(
      check_values(c.weight, static_cast<std::size_t>(out) * in * kernel, path + ".weight"));
  if (!c.bias.empty()) {
    T2MX_RETURN_IF_ERROR(check_values(c.bias, out, path + ".bias"));
  }
  const fb::DType dtype = weight_dtype(path);
  record(path, dtype, c.weight.size() + c.bias.size());
  return make_conv1d(c.weight, out, in, kernel, c.bias, dilation, dilation * (kernel - 1) / 2,
                     quantization(path, dtype));
}

Result<std::unique_ptr<fb::LayerNormT>> FileBuilder::layer_norm(const FloatLayerNorm& ln,
                                                                const std::string& path,
                                                                std::uint32_t dim) {
  T2MX_RETURN_IF_ERROR(check_values(ln.weight, dim, path + ".weight"));
  T2MX_RETURN_IF_ERROR(check_values(ln.bias, dim, path + ".bias"));
  if (!(std::isfinite(ln.epsilon) && ln.epsilon > 0.0f)) return bad(path + ".epsilon", "not > 0");
  return make_layer_norm(ln.weight, ln.bias, ln.epsilon);
}

Result<std::unique_ptr<fb::TransformerBlockT>> FileBuilder::block(const FloatBlock& b,
                                                                  const std::string& path,
                                                                  std::uint32_t width,
                                                                  std::uint32_t ff) {
  auto out = std::make_unique<fb::TransformerBlockT>();
  T2MX_ASSIGN_OR_RETURN(out->ln1, layer_norm(b.ln1, path + ".ln1", width));
  out->attn = std::make_unique<fb::AttentionT>();
  T2MX_ASSIGN_OR_RETURN(out->attn->query,
                        linear(b.query, path + ".attn.query", width, width, true));
  T2MX_ASSIGN_OR_RETURN(out->attn->key, linear(b.key, path + ".attn.key", width, width, true));
  T2MX_ASSIGN_OR_RETURN(out->attn->value,
                        linear(b.value, path + ".attn.value", width, width, true));
  T2MX_ASSIGN_OR_RETURN(out->attn->out, linear(b.out, path + ".attn.out", width, width, true));
  T2MX_ASSIGN_OR_RETURN(out->ln2, layer_norm(b.ln2, path + ".ln2", width));
  out->mlp = std::make_unique<fb::MlpT>();
  T2MX_ASSIGN_OR_RETURN(out->mlp->fc, linear(b.fc, path + ".mlp.fc", ff, width, true));
  T2MX_ASSIGN_OR_RETURN(out->mlp->proj, linear(b.proj, path + ".mlp.proj", width, ff, true));
  return out;
}

// A lookup table [rows][width]: int8 per row (row-major), or float where kept.
Result<std::unique_ptr<fb::TensorT>> FileBuilder::table(const std::vector<float>& values,
                                                        std::uint32_t rows, std::uint32_t width,
                                                        const std::string& path) {
  T2MX_RETURN_IF_ERROR(check_values(values, static_cast<std::size_t>(rows) * width, path));
  const fb::DType dtype = weight_dtype(path);
  record(path, dtype, values.size());
  switch (dtype) {
    case fb::DType::INT8:
      return std::make_unique<fb::TensorT>(quantize_per_channel(values, {rows, width}, 0));
    case fb::DType::FP16:
      return std::make_unique<fb::TensorT>(fp16_tensor(values, {rows, width}));
    default:
      return std::make_unique<fb::TensorT>(float_tensor(values, {rows, width}));
  }
}

Result<std::unique_ptr<fb::TextEncoderT>> FileBuilder::text_encoder() {
  const FloatTextEncoder& f = m_.text;
  const std::string path = "text_encoder";
  if (f.width == 0 || f.num_heads == 0 || f.width % f.num_heads != 0 || f.ff_dim == 0 ||
      f.embed_dim == 0 || f.context_length < 2) {
    return bad(path,
               "width, num_heads (dividing width), ff_dim, embed_dim must be >= 1 and "
               "context_length >= 2");
  }
  if (f.merges.empty()) return bad(path + ".tokenizer.merges", "empty");
  auto t = std::make_unique<fb::TextEncoderT>();
  t->tokenizer = std::make_unique<fb::TokenizerT>();
  fb::TokenizerT& tok = *t->tokenizer;
  for (std::uint32_t i = 0; i < 256; ++i) tok.vocab.push_back(clip_byte_symbol(i));
  for (std::uint32_t i = 0; i < 256; ++i) tok.vocab.push_back(clip_byte_symbol(i) + "</w>");
  Sha256 hash;
  for (std::size_t i = 0; i < f.merges.size(); ++i) {
    const std::string& merge = f.merges[i];
    const std::size_t space = merge.find(' ');
    if (space == std::string::npos || space == 0 || space + 1 == merge.size() ||
        merge.find(' ', space + 1) != std::string::npos) {
      return bad(indexed(path + ".tokenizer.merges", i), "expected \"left right\"");
    }
    tok.merges.push_back(merge);
    tok.vocab.push_back(merge.substr(0, space) + merge.substr(space + 1));
    hash.update(merge.data(), merge.size());
    hash.update("\n", 1);
  }
  char hex[65];
  hash.finish_hex(hex);
  tok.merges_sha256 = hex;
  tok.vocab.push_back("<|startoftext|>");
  tok.vocab.push_back("<|endoftext|>");
  tok.sot_token = static_cast<std::uint32_t>(tok.vocab.size() - 2);
  tok.eot_token = static_cast<std::uint32_t>(tok.vocab.size() - 1);
  tok.lowercase = true;
  t->vocab_size = f.vocab_size();
  t->context_length = f.context_length;
  t->width = f.width;
  t->num_heads = f.num_heads;
  t->ff_dim = f.ff_dim;
  t->activation = f.activation;
  t->embed_dim = f.embed_dim;
  T2MX_ASSIGN_OR_RETURN(t->token_embedding, table(f.token_embedding, t->vocab_size, f.width,
                                                  path + ".token_embedding"));
  const std::string pos = path + ".positional_embedding";
  T2MX_RETURN_IF_ERROR(check_values(f.positional_embedding,
                                    static_cast<std::size_t>(f.context_length) * f.width, pos));
  // Added to the token embedding: fp16 unless the whole file is fp32.
  t->positional_embedding = std::make_unique<fb::TensorT>(
      o_.fp32 ? float_tensor(f.positional_embedding, {f.context_length, f.width})
              : fp16_tensor(f.positional_embedding, {f.context_length, f.width}));
  if (f.blocks.empty()) return bad(path + ".blocks", "empty");
  for (std::size_t i = 0; i < f.blocks.size(); ++i) {
    T2MX_ASSIGN_OR_RETURN(auto b,
                          block(f.blocks[i], indexed(path + ".blocks", i), f.width, f.ff_dim));
    t->blocks.push_back(std::move(b));
  }
  T2MX_ASSIGN_OR_RETURN(t->ln_final, layer_norm(f.ln_final, path + ".ln_final", f.width));
  T2MX_ASSIGN_OR_RETURN(t->text_projection, linear(f.projection, path + ".text_projection",
                                                   f.embed_dim, f.width, false));
  return t;
}

Result<std::unique_ptr<fb::GptT>> FileBuilder::gpt(std::uint32_t codebook_size) {
  const FloatGpt& f = m_.gpt;
  const std::string path = "gpt";
  const std::uint32_t e = f.embed_dim;
  if (e == 0 || f.num_heads == 0 || e % f.num_heads != 0 || f.ff_dim == 0) {
    return bad(path, "embed_dim, num_heads (dividing embed_dim), ff_dim must be >= 1");
  }
  if (f.block_size < m_.max_tokens + 1) {
    return Status::error(StatusCode::kInvalidArgument,
                         "gpt.block_size: %u, expected >= max_tokens + 1 = %u", f.block_size,
                         m_.max_tokens + 1);
  }
  auto g = std::make_unique<fb::GptT>();
  g->embed_dim = e;
  g->num_heads = f.num_heads;
  g->ff_dim = f.ff_dim;
  g->activation = f.activation;
  g->block_size = f.block_size;
  g->positional_encoding = fb::PositionalEncoding::SINUSOIDAL;
  g->cond_dim = m_.text.embed_dim;
  T2MX_ASSIGN_OR_RETURN(g->cond_projection, linear(f.cond_projection, path + ".cond_projection", e,
                                                   m_.text.embed_dim, true));
  T2MX_ASSIGN_OR_RETURN(g->token_embedding,
                        table(f.token_embedding, codebook_size + 2, e, path + ".token_embedding"));
  if (f.base_blocks.empty()) return bad(path + ".base_blocks", "empty");
  for (std::size_t i = 0; i < f.base_blocks.size(); ++i) {
    T2MX_ASSIGN_OR_RETURN(auto b,
                          block(f.base_blocks[i], indexed(path + ".base_blocks", i), e, f.ff_dim));
    g->base_blocks.push_back(std::move(b));
  }
  bool has_body = false;
  for (const FloatGptBranch& fb_branch : f.branches) {
    const std::string bpath = path + ".branches." + fb_branch.name;
    if (fb_branch.name.empty()) return bad(path + ".branches", "a branch has no name");
    for (const auto& other : g->branches) {
      if (other->name == fb_branch.name) return bad(bpath, "name repeats");
    }
    has_body |= fb_branch.modality == fb::ModalityKind::BODY;
    auto b = std::make_unique<fb::GptBranchT>();
    b->name = fb_branch.name;
    b->modality = fb_branch.modality;
    if (fb_branch.blocks.empty()) return bad(bpath + ".blocks", "empty");
    for (std::size_t i = 0; i < fb_branch.blocks.size(); ++i) {
      T2MX_ASSIGN_OR_RETURN(auto block_t,
                            block(fb_branch.blocks[i], indexed(bpath + ".blocks", i), e, f.ff_dim));
      b->blocks.push_back(std::move(block_t));
    }
    T2MX_ASSIGN_OR_RETURN(b->ln_f, layer_norm(fb_branch.ln_f, bpath + ".ln_f", e));
    T2MX_ASSIGN_OR_RETURN(b->head,
                          linear(fb_branch.head, bpath + ".head", codebook_size + 1, e, false));
    g->branches.push_back(std::move(b));
  }
  if (!has_body) return bad(path + ".branches", "no body branch");
  return g;
}

Result<std::unique_ptr<fb::ModalityT>> FileBuilder::modality(const FloatModality& f) {
  const std::string path = std::string("modalities.") + model::modality_name(f.kind);
  const std::uint32_t dim = feature_dim_of(f.kind, f.feature_layout);
  if (dim == 0 || f.feature_dim != dim) {
    return Status::error(StatusCode::kInvalidArgument,
                         "%s.feature_dim: %u, expected %u for the %s layout", path.c_str(),
                         f.feature_dim, dim, fb::EnumNameFeatureLayout(f.feature_layout));
  }
  auto m = std::make_unique<fb::ModalityT>();
  m->kind = f.kind;
  m->feature_layout = f.feature_layout;
  m->layout_version = 1;
  m->feature_dim = dim;
  for (const SegmentSpec& s : feature_segments(f.kind, f.feature_layout)) {
    auto segment = std::make_unique<fb::FeatureSegmentT>();
    segment->name = s.name;
    segment->offset = s.offset;
    segment->length = s.length;
    m->segments.push_back(std::move(segment));
  }
  T2MX_RETURN_IF_ERROR(check_values(f.mean, dim, path + ".mean"));
  T2MX_RETURN_IF_ERROR(check_values(f.std, dim, path + ".std"));
  for (std::size_t i = 0; i < f.std.size(); ++i) {
    if (f.std[i] <= 0.0f) return bad(indexed(path + ".std", i), "not > 0");
  }
  m->mean = std::make_unique<fb::TensorT>(float_tensor(f.mean, {dim}));
  m->std = std::make_unique<fb::TensorT>(float_tensor(f.std, {dim}));
  if (f.codebook_size == 0 || f.code_dim == 0) return bad(path, "empty codebook");
  m->codebook_size = f.codebook_size;
  m->code_dim = f.code_dim;
  T2MX_RETURN_IF_ERROR(check_values(
      f.codebook, static_cast<std::size_t>(f.codebook_size) * f.code_dim, path + ".codebook"));
  // Decoded tokens start here: the codebook stays fp32 (small, and exact for the decoders).
  m->codebook =
      std::make_unique<fb::TensorT>(float_tensor(f.codebook, {f.codebook_size, f.code_dim}));

  const FloatDecoder& d = f.decoder;
  const std::string dpath = path + ".decoder";
  if (d.width == 0 || d.depth == 0 || d.dilations.size() != d.depth ||
      d.stages.size() != d.down_t || (1u << d.down_t) != m_.downsampling) {
    return bad(dpath,
               "width, depth (= dilations), down_t (= stages, 2^down_t = downsampling) "
               "disagree");
  }
  auto dec = std::make_unique<fb::VqDecoderT>();
  dec->width = d.width;
  dec->down_t = d.down_t;
  dec->depth = d.depth;
  dec->dilations = d.dilations;
  dec->padding_mode = d.padding_mode;
  dec->lookahead_frames = d.padding_mode == fb::PaddingMode::CAUSAL ? d.lookahead_frames : 0;
  const std::uint32_t w = d.width;
  T2MX_ASSIGN_OR_RETURN(dec->conv_in, conv(d.conv_in, dpath + ".conv_in", w, f.code_dim, 3, 1));
  for (std::size_t s = 0; s < d.stages.size(); ++s) {
    const FloatUpStage& fs = d.stages[s];
    const std::string spath = indexed(dpath + ".stages", s);
    if (fs.conv1.size() != d.depth || fs.conv2.size() != d.depth) {
      return bad(spath, "residual blocks != depth");
    }
    auto stage = std::make_unique<fb::UpStageT>();
    for (std::size_t b = 0; b < d.depth; ++b) {
      const std::string rpath = indexed(spath + ".res_blocks", b);
      auto r = std::make_unique<fb::ResBlockT>();
      T2MX_ASSIGN_OR_RETURN(r->conv1, conv(fs.conv1[b], rpath + ".conv1", w, w, 3, d.dilations[b]));
      T2MX_ASSIGN_OR_RETURN(r->conv2, conv(fs.conv2[b], rpath + ".conv2", w, w, 1, 1));
      stage->res_blocks.push_back(std::move(r));
    }
    T2MX_ASSIGN_OR_RETURN(stage->conv, conv(fs.conv, spath + ".conv", w, w, 3, 1));
    dec->stages.push_back(std::move(stage));
  }
  T2MX_ASSIGN_OR_RETURN(dec->conv_mid, conv(d.conv_mid, dpath + ".conv_mid", w, w, 3, 1));
  T2MX_ASSIGN_OR_RETURN(dec->conv_out, conv(d.conv_out, dpath + ".conv_out", dim, w, 3, 1));
  m->decoder = std::move(dec);
  return m;
}

std::unique_ptr<fb::ProvenanceT> FileBuilder::provenance() const {
  auto p = std::make_unique<fb::ProvenanceT>();
  p->converter_version = model::t2mx_version_string();
  p->description = m_.description;
  p->seed = m_.seed;
  p->random_weights = m_.random_weights;
  p->created_unix_s = 0;  // reproducible: the same inputs give the same bytes
  for (const FloatSource& s : m_.sources) {
    auto source = std::make_unique<fb::SourceCheckpointT>();
    source->role = s.role;
    source->path = s.path;
    source->sha256 = s.sha256;
    p->sources.push_back(std::move(source));
  }
  p->quantization = std::make_unique<fb::QuantizationSettingsT>();
  auto& q = *p->quantization;
  if (o_.fp32) {
    q.weights = "fp32 everywhere (--fp32): the float model's values exactly";
    q.activations = "fp32";
    q.calibration = "none needed";
  } else {
    q.weights =
        "int8 symmetric per output channel (fp32 scales), packed for t2mx's GEMM kernels "
        "(INT8_GEMM_16X4); embedding tables int8 per row; codebooks, norms, statistics fp32; "
        "text positional embedding fp16";
    for (const KeepFloat& k : o_.keep_float) {
      q.weights += std::string("; kept ") + (k.dtype == fb::DType::FP16 ? "fp16" : "fp32") + ": " +
                   k.pattern;
    }
    if (o_.static_inputs.empty()) {
      q.activations =
          "int8 layers take dynamic per-row int8 input (one scale per row or frame, measured at "
          "run time); residual streams, layer norms, softmax fp32";
      q.calibration = o_.calibration.empty() ? "none: dynamic per-row scales need no calibration"
                                             : o_.calibration;
    } else {
      q.activations = std::to_string(static_used_) +
                      " int8 layers take a static per-tensor int8 input (calibrated scale "
                      "and zero point), the other int8 layers dynamic per-row input; residual "
                      "streams, layer norms, softmax fp32";
      q.calibration = o_.calibration.empty() ? "static scales given by the caller" : o_.calibration;
    }
  }
  return p;
}

Result<BuiltModel> FileBuilder::build() {
  if (m_.fps == 0 || m_.max_tokens == 0 || m_.downsampling == 0 ||
      (m_.downsampling & (m_.downsampling - 1)) != 0) {
    return bad("model", "fps and max_tokens must be >= 1 and downsampling a power of two");
  }
  if (!m_.canonical_rest_joints.empty()) {
    T2MX_RETURN_IF_ERROR(check_values(m_.canonical_rest_joints, 165, "canonical_rest_joints"));
  }
  const FloatModality* body = nullptr;
  for (const FloatModality& f : m_.modalities) {
    if (f.kind == fb::ModalityKind::BODY) body = &f;
  }
  if (body == nullptr) return bad("modalities", "no body modality");
  const std::uint32_t k = body->codebook_size;
  for (const FloatModality& f : m_.modalities) {
    if (f.codebook_size != k) {
      return Status::error(StatusCode::kInvalidArgument,
                           "modalities.%s.codebook_size: %u, but the body's is %u (one K for "
                           "every modality: END = K)",
                           model::modality_name(f.kind), f.codebook_size, k);
    }
  }
  BuiltModel built;
  built.model = std::make_unique<fb::ModelT>();
  fb::ModelT& out = *built.model;
  out.version = current_schema_version();
  out.fps = m_.fps;
  out.downsampling = m_.downsampling;
  out.max_tokens = m_.max_tokens;
  out.end_token = k;
  out.pad_token = k + 1;
  out.canonical_rest_joints = m_.canonical_rest_joints;
  for (const FloatModality& f : m_.modalities) {
    T2MX_ASSIGN_OR_RETURN(auto modality_t, modality(f));
    out.modalities.push_back(std::move(modality_t));
  }
  T2MX_ASSIGN_OR_RETURN(out.text_encoder, text_encoder());
  T2MX_ASSIGN_OR_RETURN(out.gpt, gpt(k));
  for (std::size_t i = 0; i < o_.keep_float.size(); ++i) {
    if (!pattern_used_[i]) {
      return Status::error(StatusCode::kInvalidArgument,
                           "--keep-float '%s' matches no layer (layers are named like "
                           "gpt.base_blocks.0.attn.query; see --json)",
                           o_.keep_float[i].pattern.c_str());
    }
  }
  for (const auto& [path, input] : o_.static_inputs) {
    if (std::find(layer_paths_.begin(), layer_paths_.end(), path) == layer_paths_.end()) {
      return Status::error(StatusCode::kInvalidArgument,
                           "static input scale for '%s', which is no linear or conv layer of "
                           "the model",
                           path.c_str());
    }
    if (!(std::isfinite(input.scale) && input.scale > 0.0f) || input.zero_point < -128 ||
        input.zero_point > 127) {
      return Status::error(StatusCode::kInvalidArgument,
                           "%s: static input scale %g, zero point %d (needs a finite scale > 0 "
                           "and a zero point in -128..127)",
                           path.c_str(), static_cast<double>(input.scale), input.zero_point);
    }
  }
  out.provenance = provenance();
  built.layers = std::move(layers_);
  return built;
}

std::vector<SegmentSpec> to_specs(const motion::FeatureSegment* segments, std::size_t count,
                                  const char* prefix) {
  std::vector<SegmentSpec> out;
  const std::size_t skip = std::char_traits<char>::length(prefix);
  for (std::size_t i = 0; i < count; ++i) {
    // "body.root" -> "root": the modality already says whose segment it is.
    const char* name = segments[i].name;
    if (std::char_traits<char>::compare(name, prefix, skip) == 0) name += skip;
    out.push_back({name, static_cast<std::uint32_t>(segments[i].offset),
                   static_cast<std::uint32_t>(segments[i].length)});
  }
  return out;
}

}  // namespace

std::string clip_byte_symbol(std::uint32_t index) {
  std::uint8_t utf8[4];
  const int32_t code_point =
      text::byte_to_alphabet(text::symbol_id_byte(static_cast<int32_t>(index)));
  const int32_t n = text::encode_utf8(code_point, utf8);
  return std::string(reinterpret_cast<const char*>(utf8), static_cast<std::size_t>(n));
}

std::vector<SegmentSpec> feature_segments(fb::ModalityKind kind, fb::FeatureLayout layout) {
  if (layout == fb::FeatureLayout::HUMANML3D_263) {
    if (kind != fb::ModalityKind::BODY) return {};
    const motion::FeatureSegment segments[] = {
        motion::kHumanMl3dRootSegment, motion::kHumanMl3dPositionsSegment,
        motion::kHumanMl3dRotationsSegment, motion::kHumanMl3dVelocitiesSegment,
        motion::kHumanMl3dContactsSegment};
    return to_specs(segments, std::size(segments), "humanml3d.");
  }
  switch (kind) {
    case fb::ModalityKind::BODY:
      return to_specs(motion::kBodySegments, std::size(motion::kBodySegments), "body.");
    case fb::ModalityKind::HAND:
      return to_specs(motion::kHandSegments, std::size(motion::kHandSegments), "hand.");
    case fb::ModalityKind::FACE:
      return to_specs(motion::kFaceSegments, std::size(motion::kFaceSegments), "face.");
  }
  return {};
}

std::uint32_t feature_dim_of(fb::ModalityKind kind, fb::FeatureLayout layout) {
  std::uint32_t dim = 0;
  for (const SegmentSpec& s : feature_segments(kind, layout)) dim += s.length;
  return dim;
}

bool glob_matches(const std::string& pattern, const std::string& text) {
  // Iterative wildcard match with one backtrack point (the last '*').
  std::size_t p = 0, t = 0, star = std::string::npos, resume = 0;
  while (t < text.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == text[t])) {
      ++p, ++t;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      resume = t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++resume;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

Result<BuiltModel> build_model_file(const FloatModel& source, const WriteOptions& options) {
  return FileBuilder(source, options).build();
}

}  // namespace t2mx::converter
