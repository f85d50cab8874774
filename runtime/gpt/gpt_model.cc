// Preparing the text encoder and GPT of a model for the device (see gpt_model.h).
#include "runtime/gpt/gpt_model.h"

#include <cstring>
#include <string_view>

#include "runtime/core/half.h"
#include "runtime/gpt/exact_math.h"
#include "runtime/gpt/token_sampler.h"
#include "runtime/model/tensor_view.h"
#include "runtime/text/encode_workspace.h"

namespace t2mx::gpt {
namespace {

LayerNormParams layer_norm_of(const fb::LayerNorm& ln) {
  return {model::view_of(ln.weight()).as<float>(), model::view_of(ln.bias()).as<float>(),
          ln.epsilon()};
}

EmbeddingTable table_of(const fb::Tensor* tensor) {
  const model::TensorView v = model::view_of(tensor);
  EmbeddingTable t;
  t.dtype = v.dtype;
  t.data = v.data;
  t.row_scales = v.scales;
  t.rows = static_cast<int>(v.shape[0]);
  t.width = static_cast<int>(v.shape[1]);
  return t;
}

Result<DenseLayer> dense(const fb::Linear* layer, int in, int out, const char* what) {
  Result<DenseLayer> d = DenseLayer::create(*layer, in, out);
  if (!d.ok()) return d.status().with_context("%s", what);
  return d;
}

Result<std::vector<BlockLayers>> blocks_of(
    const flatbuffers::Vector<flatbuffers::Offset<fb::TransformerBlock>>& blocks, int width, int ff,
    const char* what) {
  std::vector<BlockLayers> out;
  for (const fb::TransformerBlock* b : blocks) {
    BlockLayers l;
    l.ln1 = layer_norm_of(*b->ln1());
    l.ln2 = layer_norm_of(*b->ln2());
    T2MX_ASSIGN_OR_RETURN(l.query, dense(b->attn()->query(), width, width, what));
    T2MX_ASSIGN_OR_RETURN(l.key, dense(b->attn()->key(), width, width, what));
    T2MX_ASSIGN_OR_RETURN(l.value, dense(b->attn()->value(), width, width, what));
    T2MX_ASSIGN_OR_RETURN(l.out, dense(b->attn()->out(), width, width, what));
    T2MX_ASSIGN_OR_RETURN(l.fc, dense(b->mlp()->fc(), width, ff, what));
    T2MX_ASSIGN_OR_RETURN(l.proj, dense(b->mlp()->proj(), ff, width, what));
    out.push_back(std::move(l));
  }
  return out;
}

std::size_t max_of(std::size_t a, std::size_t b) {
  return a > b ? a : b;
}

}  // namespace

void EmbeddingTable::row(int id, float* out) const {
  const std::size_t at = static_cast<std::size_t>(id) * width;
  switch (dtype) {
    case fb::DType::INT8: {
      const auto* q = static_cast<const std::int8_t*>(data) + at;
      const float scale = row_scales[id];
      for (int i = 0; i < width; ++i) out[i] = static_cast<float>(q[i]) * scale;
      break;
    }
    case fb::DType::FP16: {
      const auto* h = static_cast<const std::uint16_t*>(data) + at;
      for (int i = 0; i < width; ++i) out[i] = half_to_float(h[i]);
      break;
    }
    default:
      std::memcpy(out, static_cast<const float*>(data) + at, sizeof(float) * width);
      break;
  }
}

void sinusoidal_positions(int positions, int embed_dim, float* out) {
  constexpr double kLog10000 = 9.21034037197618273607;  // ln(10000)
  for (int i = 0; i < embed_dim; i += 2) {
    const double frequency = exact_exp(-static_cast<double>(i) * kLog10000 / embed_dim);
    for (int p = 0; p < positions; ++p) {
      double s, c;
      exact_sin_cos(p * frequency, &s, &c);
      out[static_cast<std::size_t>(p) * embed_dim + i] = static_cast<float>(s);
      if (i + 1 < embed_dim)
        out[static_cast<std::size_t>(p) * embed_dim + i + 1] = static_cast<float>(c);
    }
  }
}

Result<std::unique_ptr<GptModel>> GptModel::prepare(const model::Model& model) {
  std::unique_ptr<GptModel> m(new GptModel());
  m->model_ = &model;
  const fb::TextEncoder& t = model.text_encoder();
  const fb::Gpt& g = model.gpt();

  // The tokenizer from the file's merges (verified: CLIP's layout, the trained merges' hash).
  const auto& merges = *t.tokenizer()->merges();
  std::vector<std::string_view> views;
  views.reserve(merges.size());
  for (const flatbuffers::String* merge : merges) views.emplace_back(merge->data(), merge->size());
  text::TokenizerOptions options;
  options.max_merges = static_cast<int32_t>(views.size());
  options.max_input_bytes = kMaxTextBytes;
  Result<text::ClipTokenizer> tokenizer =
      text::ClipTokenizer::from_merges(views.data(), views.size(), options);
  if (!tokenizer.ok()) return tokenizer.status().with_context("text_encoder.tokenizer");
  m->tokenizer_.emplace(std::move(tokenizer).value());

  TextEncoderLayers& text = m->text_;
  text.vocab = static_cast<int>(t.vocab_size());
  text.context = static_cast<int>(t.context_length());
  text.width = static_cast<int>(t.width());
  text.heads = static_cast<int>(t.num_heads());
  text.ff = static_cast<int>(t.ff_dim());
  text.embed_dim = static_cast<int>(t.embed_dim());
  text.tokens = table_of(t.token_embedding());
  text.positions = table_of(t.positional_embedding());
  T2MX_ASSIGN_OR_RETURN(text.blocks, blocks_of(*t.blocks(), text.width, text.ff, "text_encoder"));
  text.ln_final = layer_norm_of(*t.ln_final());
  T2MX_ASSIGN_OR_RETURN(text.projection, dense(t.text_projection(), text.width, text.embed_dim,
                                               "text_encoder.text_projection"));

  m->embed_dim_ = static_cast<int>(g.embed_dim());
  m->heads_ = static_cast<int>(g.num_heads());
  m->ff_dim_ = static_cast<int>(g.ff_dim());
  m->activation_ = g.activation();
  m->max_tokens_ = static_cast<int>(model.file().max_tokens());
  m->block_size_ = m->max_tokens_ + 1;  // the verifier guarantees block_size >= this
  m->codebook_size_ = static_cast<int>(model.file().end_token());
  T2MX_ASSIGN_OR_RETURN(m->cond_projection_,
                        dense(g.cond_projection(), static_cast<int>(g.cond_dim()), m->embed_dim_,
                              "gpt.cond_projection"));
  m->token_table_ = table_of(g.token_embedding());
  m->position_table_.resize(static_cast<std::size_t>(m->block_size_) * m->embed_dim_);
  sinusoidal_positions(m->block_size_, m->embed_dim_, m->position_table_.data());
  T2MX_ASSIGN_OR_RETURN(m->base_blocks_,
                        blocks_of(*g.base_blocks(), m->embed_dim_, m->ff_dim_, "gpt.base_blocks"));
  m->cache_layers_ = static_cast<int>(m->base_blocks_.size());
  if (g.branches()->size() > 8) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "gpt.branches: %u, this runtime runs at most 8", g.branches()->size());
  }
  for (const fb::GptBranch* b : *g.branches()) {
    BranchLayers branch;
    branch.name = b->name()->str();
    branch.modality = b->modality();
    T2MX_ASSIGN_OR_RETURN(branch.blocks,
                          blocks_of(*b->blocks(), m->embed_dim_, m->ff_dim_, "gpt.branches"));
    branch.ln_f = layer_norm_of(*b->ln_f());
    T2MX_ASSIGN_OR_RETURN(branch.head,
                          dense(b->head(), m->embed_dim_, m->logits_count(), "gpt.branches.head"));
    m->cache_layers_ += static_cast<int>(branch.blocks.size());
    m->branches_.push_back(std::move(branch));
  }
  T2MX_RETURN_IF_ERROR(m->plan_session());
  return m;
}

int GptModel::branch_index(fb::ModalityKind modality) const {
  for (std::size_t i = 0; i < branches_.size(); ++i) {
    if (branches_[i].modality == modality) return static_cast<int>(i);
  }
  return -1;
}

std::size_t GptModel::cache_floats_per_layer() const {
  return static_cast<std::size_t>(block_size_) * embed_dim_;  // heads x positions x head_dim
}

std::size_t GptModel::kv_cache_bytes() const {
  return 2 * sizeof(float) * cache_floats_per_layer() * static_cast<std::size_t>(cache_layers_);
}

Status GptModel::plan_session() {
  // Lifetimes: 0 = encoding the text, 1 = GPT steps; what both need lives over 0..1.
  constexpr int kText = 0, kStep = 1;
  arena::ArenaLayout& l = layout_;
  SessionBuffers& b = buffers_;
  const std::size_t caches = cache_floats_per_layer() * static_cast<std::size_t>(cache_layers_);
  b.k_cache = l.add_array<float>("gpt.k_cache", caches, kText, kStep);
  b.v_cache = l.add_array<float>("gpt.v_cache", caches, kText, kStep);
  b.condition =
      l.add_array<float>("gpt.condition", static_cast<std::size_t>(text_.embed_dim), kText, kStep);
  const std::size_t branches = branches_.size();
  b.logits = l.add_array<float>("gpt.logits", branches * static_cast<std::size_t>(logits_count()),
                                kText, kStep);
  b.sampler = l.add("gpt.sampler", TokenSampler::scratch_bytes(logits_count()), 64, kText, kStep);
  b.tokenizer = l.add("text.tokenizer_workspace",
                      text::EncodeWorkspace::required_bytes(kMaxTextBytes), 64, kText, kStep);

  const std::size_t rows = static_cast<std::size_t>(text_.context);
  const std::size_t w = static_cast<std::size_t>(text_.width),
                    f = static_cast<std::size_t>(text_.ff);
  b.text_x = l.add_array<float>("text.x", rows * w, kText, kText);
  b.text_h = l.add_array<float>("text.h", rows * w, kText, kText);
  b.text_q = l.add_array<float>("text.q", rows * w, kText, kText);
  b.text_k = l.add_array<float>("text.k", rows * w, kText, kText);
  b.text_v = l.add_array<float>("text.v", rows * w, kText, kText);
  b.text_a = l.add_array<float>("text.attention", rows * w, kText, kText);
  b.text_m = l.add_array<float>("text.mlp", rows * f, kText, kText);
  b.text_q8 =
      l.add("text.quantized",
            DenseLayer::quantized_bytes(static_cast<int>(rows), static_cast<int>(max_of(w, f))), 64,
            kText, kText);
  b.text_scales = l.add_array<float>("text.row_scales", rows, kText, kText);
  b.text_scores = l.add_array<float>("text.scores", rows * rows, kText, kText);

  // One slot per branch plus one for the base, so branches can run side by side.
  const std::size_t slots = branches + 1;
  const std::size_t e = static_cast<std::size_t>(embed_dim_),
                    ff = static_cast<std::size_t>(ff_dim_);
  const std::size_t widest = max_of(max_of(e, ff), static_cast<std::size_t>(text_.embed_dim));
  b.step_x = l.add_array<float>("gpt.x", slots * e, kStep, kStep);
  b.step_h = l.add_array<float>("gpt.h", slots * e, kStep, kStep);
  b.step_q = l.add_array<float>("gpt.q", slots * e, kStep, kStep);
  b.step_kv = l.add_array<float>("gpt.kv", slots * 2 * e, kStep, kStep);
  b.step_a = l.add_array<float>("gpt.attention", slots * e, kStep, kStep);
  b.step_m = l.add_array<float>("gpt.mlp", slots * ff, kStep, kStep);
  b.step_q8 =
      l.add("gpt.quantized",
            slots * ((DenseLayer::quantized_bytes(1, static_cast<int>(widest)) + 63) / 64 * 64), 64,
            kStep, kStep);
  b.step_scales = l.add_array<float>("gpt.row_scales", slots * 16, kStep, kStep);
  b.step_scores =
      l.add_array<float>("gpt.scores", slots * static_cast<std::size_t>(block_size_), kStep, kStep);
  return l.plan();
}

}  // namespace t2mx::gpt
