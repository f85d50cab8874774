// One generation's state and the text encoder / GPT step arithmetic (see gpt_session.h). The
// step reads top to bottom in the order of the math; every kernel call is a raw table entry
// whose shapes the model fixed at load.
#include "runtime/gpt/gpt_session.h"

#include <algorithm>
#include <cstring>

#include "runtime/kernels/float_kernels.h"

namespace t2mx::gpt {
namespace {

void add_into(float* x, const float* y, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) x[i] += y[i];
}

template <typename T>
Result<T*> buffer_of(const GptModel& model, const arena::Arena& arena, arena::BufferId id) {
  T2MX_ASSIGN_OR_RETURN(void* p, model.layout().pointer(arena, id));
  return static_cast<T*>(p);
}

// Whether the query, key and value layers can share one quantization of their input.
bool shares_input(const BlockLayers& b) {
  return b.query.int8() && b.key.int8() && b.value.int8() && !b.query.static_input() &&
         !b.key.static_input() && !b.value.static_input();
}

// A product of `layer` on fp32 rows `x` (quantized into `scratch` first for int8 layers).
Product product_of(const DenseLayer& layer, const float* x, int rows, QuantizedRows scratch,
                   float* y) {
  if (layer.int8()) layer.quantize_input(x, rows, scratch);
  return Product{&layer, x, scratch, y};
}

}  // namespace

void GptSession::run_batch(const Product* batch, int n, int rows) {
  run_products(batch, n, rows, pool_);
  if (observer_ == nullptr) return;
  for (int i = 0; i < n; ++i) observer_->on_layer(*batch[i].layer, batch[i].x, rows, batch[i].y);
}

void GptSession::run_layer(const DenseLayer& layer, const float* x, int rows, QuantizedRows scratch,
                           float* y) {
  layer.run(x, rows, scratch, y, pool_);
  if (observer_ != nullptr) observer_->on_layer(layer, x, rows, y);
}

// Query, key and value of `h` as three products (appended to `batch`), quantizing h once when
// they can share it; otherwise (some kept float) they run one after another.
void GptSession::add_qkv(const BlockLayers& b, const float* h, int rows, QuantizedRows scratch,
                         float* q, float* k, float* v, Product* batch, int* n) {
  if (shares_input(b)) {
    b.query.quantize_input(h, rows, scratch);
    batch[(*n)++] = Product{&b.query, h, scratch, q};
    batch[(*n)++] = Product{&b.key, h, scratch, k};
    batch[(*n)++] = Product{&b.value, h, scratch, v};
    return;
  }
  run_layer(b.query, h, rows, scratch, q);
  run_layer(b.key, h, rows, scratch, k);
  run_layer(b.value, h, rows, scratch, v);
}

std::size_t GptSession::required_bytes(const GptModel& model) {
  return model.layout().required_bytes();
}

std::size_t GptSession::required_alignment(const GptModel& model) {
  return model.layout().required_alignment();
}

Result<GptSession> GptSession::create(const GptModel& model, void* buffer, std::size_t bytes,
                                      platform::ThreadPool* pool) {
  T2MX_ASSIGN_OR_RETURN(arena::Arena arena, model.layout().wrap_arena(buffer, bytes));
  return bind(model, std::move(arena), pool);
}

Result<GptSession> GptSession::create(const GptModel& model, platform::ThreadPool* pool) {
  T2MX_ASSIGN_OR_RETURN(arena::Arena arena, model.layout().allocate_arena());
  return bind(model, std::move(arena), pool);
}

Result<GptSession> GptSession::bind(const GptModel& model, arena::Arena arena,
                                    platform::ThreadPool* pool) {
  GptSession s;
  s.model_ = &model;
  s.pool_ = pool;
  s.arena_ = std::move(arena);
  const SessionBuffers& b = model.buffers();
  const arena::Arena& a = s.arena_;
  T2MX_ASSIGN_OR_RETURN(s.k_cache_, buffer_of<float>(model, a, b.k_cache));
  T2MX_ASSIGN_OR_RETURN(s.v_cache_, buffer_of<float>(model, a, b.v_cache));
  T2MX_ASSIGN_OR_RETURN(s.condition_, buffer_of<float>(model, a, b.condition));
  T2MX_ASSIGN_OR_RETURN(s.logits_, buffer_of<float>(model, a, b.logits));
  T2MX_ASSIGN_OR_RETURN(s.sampler_scratch_, buffer_of<void>(model, a, b.sampler));
  T2MX_ASSIGN_OR_RETURN(s.tx_, buffer_of<float>(model, a, b.text_x));
  T2MX_ASSIGN_OR_RETURN(s.th_, buffer_of<float>(model, a, b.text_h));
  T2MX_ASSIGN_OR_RETURN(s.tq_, buffer_of<float>(model, a, b.text_q));
  T2MX_ASSIGN_OR_RETURN(s.tk_, buffer_of<float>(model, a, b.text_k));
  T2MX_ASSIGN_OR_RETURN(s.tv_, buffer_of<float>(model, a, b.text_v));
  T2MX_ASSIGN_OR_RETURN(s.ta_, buffer_of<float>(model, a, b.text_a));
  T2MX_ASSIGN_OR_RETURN(s.tm_, buffer_of<float>(model, a, b.text_m));
  T2MX_ASSIGN_OR_RETURN(s.tq8_, buffer_of<std::int8_t>(model, a, b.text_q8));
  T2MX_ASSIGN_OR_RETURN(s.tscales_, buffer_of<float>(model, a, b.text_scales));
  T2MX_ASSIGN_OR_RETURN(s.tscores_, buffer_of<float>(model, a, b.text_scores));
  T2MX_ASSIGN_OR_RETURN(s.sx_, buffer_of<float>(model, a, b.step_x));
  T2MX_ASSIGN_OR_RETURN(s.sh_, buffer_of<float>(model, a, b.step_h));
  T2MX_ASSIGN_OR_RETURN(s.sq_, buffer_of<float>(model, a, b.step_q));
  T2MX_ASSIGN_OR_RETURN(s.skv_, buffer_of<float>(model, a, b.step_kv));
  T2MX_ASSIGN_OR_RETURN(s.sa_, buffer_of<float>(model, a, b.step_a));
  T2MX_ASSIGN_OR_RETURN(s.sm_, buffer_of<float>(model, a, b.step_m));
  T2MX_ASSIGN_OR_RETURN(s.sq8_, buffer_of<std::int8_t>(model, a, b.step_q8));
  T2MX_ASSIGN_OR_RETURN(s.sscales_, buffer_of<float>(model, a, b.step_scales));
  T2MX_ASSIGN_OR_RETURN(s.sscores_, buffer_of<float>(model, a, b.step_scores));
  s.q8_slot_bytes_ = model.layout().buffer(b.step_q8).size / (model.branches().size() + 1);
  T2MX_ASSIGN_OR_RETURN(void* workspace, buffer_of<void>(model, a, b.tokenizer));
  T2MX_ASSIGN_OR_RETURN(
      text::EncodeWorkspace ws,
      text::EncodeWorkspace::bind(workspace, model.layout().buffer(b.tokenizer).size,
                                  GptModel::kMaxTextBytes));
  s.workspace_.emplace(std::move(ws));
  return s;
}

void GptSession::layer_norm(const LayerNormParams& ln, const float* x, int rows, int cols,
                            float* y) const {
  const kernels::FloatKernels& k = kernels::float_kernels();
  if (pool_ == nullptr || rows < 2) {
    k.layer_norm(x, rows, cols, ln.gamma, ln.beta, ln.eps, y);
    return;
  }
  pool_->parallel_for_per_thread(
      static_cast<std::size_t>(rows), 1, [&](std::size_t r0, std::size_t r1) {
        const std::size_t at = r0 * static_cast<std::size_t>(cols);
        k.layer_norm(x + at, static_cast<int>(r1 - r0), cols, ln.gamma, ln.beta, ln.eps, y + at);
      });
}

void GptSession::activate(float* x, int count) const {
  const kernels::FloatKernels& k = kernels::float_kernels();
  switch (model_->activation()) {
    case fb::Activation::QUICK_GELU:
      k.quick_gelu(x, count, x);
      break;
    case fb::Activation::RELU:
      for (int i = 0; i < count; ++i) x[i] = x[i] > 0.0f ? x[i] : 0.0f;
      break;
    default:
      k.gelu_erf(x, count, x);
      break;
  }
}

Status GptSession::begin(std::string_view text, TextEncoding* info) {
  begun_ = false;
  position_ = 0;
  T2MX_RETURN_IF_ERROR(model_->tokenizer().encode_context(text, *workspace_, &context_));
  if (context_.length <= 2) {
    return Status::error(StatusCode::kInvalidArgument,
                         "text: nothing to tokenize (empty or only white space)");
  }
  if (info != nullptr) {
    info->tokens = context_.length - 2;
    info->truncated = context_.truncated;
    info->input_truncated = context_.input_truncated;
    info->invalid_utf8_replaced = context_.invalid_utf8_replaced;
  }
  // Causal attention: rows after <|endoftext|> cannot change its feature, so only rows 0..eot
  // are computed.
  encode_text(context_.eot_index + 1);
  begun_ = true;
  return Status::success();
}

void GptSession::encode_text(int rows) {
  const TextEncoderLayers& t = model_->text();
  const kernels::FloatKernels& k = kernels::float_kernels();
  const std::size_t w = static_cast<std::size_t>(t.width);
  const QuantizedRows scratch{tq8_, tscales_};
  for (int r = 0; r < rows; ++r) {
    t.tokens.row(context_.ids[r], tx_ + r * w);
    t.positions.row(r, th_);
    add_into(tx_ + r * w, th_, w);
  }
  const std::size_t n = static_cast<std::size_t>(rows) * w;
  for (const BlockLayers& b : t.blocks) {
    layer_norm(b.ln1, tx_, rows, t.width, th_);
    Product batch[3];
    int products = 0;
    add_qkv(b, th_, rows, scratch, tq_, tk_, tv_, batch, &products);
    run_batch(batch, products, rows);
    const int head_dim = t.width / t.heads;
    const auto attend = [&](std::size_t r0, std::size_t r1) {
      // Each row has its own scores scratch (row r's at r * rows): rows run on any thread.
      for (std::size_t r = r0; r < r1; ++r) {
        k.attention_causal_rows(tq_, tk_, tv_, t.heads, head_dim, static_cast<int>(r),
                                static_cast<int>(r) + 1, tscores_ + r * rows, ta_);
      }
    };
    if (pool_ == nullptr) {
      attend(0, static_cast<std::size_t>(rows));
    } else {
      pool_->parallel_for(static_cast<std::size_t>(rows), 1, attend);
    }
    run_layer(b.out, ta_, rows, scratch, tq_);
    add_into(tx_, tq_, n);
    layer_norm(b.ln2, tx_, rows, t.width, th_);
    run_layer(b.fc, th_, rows, scratch, tm_);
    // The text encoder's activation is the file's text_encoder.activation (CLIP: QuickGELU).
    const fb::Activation act = model_->model().text_encoder().activation();
    const std::size_t hidden = static_cast<std::size_t>(rows) * t.ff;
    if (act == fb::Activation::QUICK_GELU) {
      k.quick_gelu(tm_, static_cast<int>(hidden), tm_);
    } else if (act == fb::Activation::GELU) {
      k.gelu_erf(tm_, static_cast<int>(hidden), tm_);
    } else {
      for (std::size_t i = 0; i < hidden; ++i) tm_[i] = tm_[i] > 0.0f ? tm_[i] : 0.0f;
    }
    run_layer(b.proj, tm_, rows, scratch, tq_);
    add_into(tx_, tq_, n);
  }
  // The feature at <|endoftext|> (the last row), through ln_final and the projection.
  const float* eot = tx_ + static_cast<std::size_t>(rows - 1) * w;
  k.layer_norm(eot, 1, t.width, t.ln_final.gamma, t.ln_final.beta, t.ln_final.eps, th_);
  run_layer(t.projection, th_, 1, scratch, condition_);
}

GptSession::Slot GptSession::slot(int i) const {
  const std::size_t e = static_cast<std::size_t>(model_->embed_dim());
  const std::size_t f = static_cast<std::size_t>(model_->ff_dim());
  const std::size_t s = static_cast<std::size_t>(i);
  return {sx_ + s * e,
          sh_ + s * e,
          sq_ + s * e,
          skv_ + s * 2 * e,
          sa_ + s * e,
          sm_ + s * f,
          sscales_ + s * 16,
          sscores_ + s * static_cast<std::size_t>(model_->positions()),
          sq8_ + s * q8_slot_bytes_};
}

void GptSession::blocks_step(const Lane* lanes, int count) {
  const kernels::FloatKernels& k = kernels::float_kernels();
  const int e = model_->embed_dim(), heads = model_->heads(), hd = e / heads;
  const int positions = model_->positions();
  Product batch[3 * kMaxLanes];
  // x += out(attention(ln1(x))): this position's key and value go into the layer's cache.
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const Lane& l = lanes[i];
    const BlockLayers& b = *l.block;
    k.layer_norm(l.slot.x, 1, e, b.ln1.gamma, b.ln1.beta, b.ln1.eps, l.slot.h);
    add_qkv(b, l.slot.h, 1, {l.slot.q8, l.slot.scales}, l.slot.q, l.slot.kv, l.slot.kv + e, batch,
            &n);
  }
  run_batch(batch, n, 1);
  n = 0;
  for (int i = 0; i < count; ++i) {
    const Lane& l = lanes[i];
    const std::size_t base = static_cast<std::size_t>(l.layer) * model_->cache_floats_per_layer();
    float* k_cache = k_cache_ + base;
    float* v_cache = v_cache_ + base;
    for (int h = 0; h < heads; ++h) {
      const std::size_t at = (static_cast<std::size_t>(h) * positions + position_) * hd;
      std::memcpy(k_cache + at, l.slot.kv + h * hd, sizeof(float) * hd);
      std::memcpy(v_cache + at, l.slot.kv + e + h * hd, sizeof(float) * hd);
    }
    const kernels::AttentionStepShape shape{heads, hd, positions, position_ + 1};
    k.attention_step(shape, l.slot.q, k_cache, v_cache, l.slot.scores, l.slot.a);
    batch[n++] = product_of(l.block->out, l.slot.a, 1, {l.slot.q8, l.slot.scales}, l.slot.q);
  }
  run_batch(batch, n, 1);
  // x += proj(act(fc(ln2(x)))).
  n = 0;
  for (int i = 0; i < count; ++i) {
    const Lane& l = lanes[i];
    add_into(l.slot.x, l.slot.q, static_cast<std::size_t>(e));
    k.layer_norm(l.slot.x, 1, e, l.block->ln2.gamma, l.block->ln2.beta, l.block->ln2.eps, l.slot.h);
    batch[n++] = product_of(l.block->fc, l.slot.h, 1, {l.slot.q8, l.slot.scales}, l.slot.m);
  }
  run_batch(batch, n, 1);
  n = 0;
  for (int i = 0; i < count; ++i) {
    const Lane& l = lanes[i];
    activate(l.slot.m, model_->ff_dim());
    batch[n++] = product_of(l.block->proj, l.slot.m, 1, {l.slot.q8, l.slot.scales}, l.slot.q);
  }
  run_batch(batch, n, 1);
  for (int i = 0; i < count; ++i) {
    add_into(lanes[i].slot.x, lanes[i].slot.q, static_cast<std::size_t>(e));
  }
}

Status GptSession::step(int input_token, StepLogits* logits) {
  if (!begun_) return Status::error(StatusCode::kFailedPrecondition, "step before begin()");
  if (logits == nullptr) return Status::error(StatusCode::kInvalidArgument, "logits is null");
  const int positions = model_->positions();
  if (position_ >= positions) {
    return Status::error(StatusCode::kOutOfRange,
                         "step: the model's longest motion (%d tokens) is reached",
                         model_->max_tokens());
  }
  if (position_ == 0 && input_token != -1) {
    return Status::error(StatusCode::kInvalidArgument,
                         "step: the first step takes no token (-1), got %d", input_token);
  }
  if (position_ > 0 && (input_token < 0 || input_token >= model_->codebook_size())) {
    return Status::error(StatusCode::kInvalidArgument,
                         "step: input token %d is not a code in [0, %d) (END ends the motion)",
                         input_token, model_->codebook_size());
  }
  const int e = model_->embed_dim();
  const int branches = static_cast<int>(model_->branches().size());
  const Slot base = slot(branches);
  // The position's input: the condition (position 0) or the previous body token.
  if (position_ == 0) {
    run_layer(model_->cond_projection(), condition_, 1, {base.q8, base.scales}, base.x);
  } else {
    model_->token_table().row(input_token, base.x);
  }
  add_into(base.x, model_->position_table() + static_cast<std::size_t>(position_) * e,
           static_cast<std::size_t>(e));
  int layer = 0;
  for (const BlockLayers& block : model_->base_blocks()) {
    const Lane lane{&block, layer++, base};
    blocks_step(&lane, 1);
  }
  // The branches are independent given the base: each continues from its output, and their
  // blocks at the same depth run side by side (their products share each dispatch).
  const kernels::FloatKernels& k = kernels::float_kernels();
  const int count = model_->logits_count();
  logits->branches = branches;
  logits->count = count;
  std::size_t depth = 0;
  for (int b = 0; b < branches; ++b) {
    std::memcpy(slot(b).x, base.x, sizeof(float) * e);
    depth = std::max(depth, model_->branches()[static_cast<std::size_t>(b)].blocks.size());
  }
  for (std::size_t d = 0; d < depth; ++d) {
    Lane lanes[kMaxLanes];
    int n = 0;
    int branch_layer = layer;
    for (int b = 0; b < branches; ++b) {
      const std::vector<BlockLayers>& blocks =
          model_->branches()[static_cast<std::size_t>(b)].blocks;
      if (d < blocks.size())
        lanes[n++] = Lane{&blocks[d], branch_layer + static_cast<int>(d), slot(b)};
      branch_layer += static_cast<int>(blocks.size());
    }
    blocks_step(lanes, n);
  }
  Product heads[kMaxLanes];
  for (int b = 0; b < branches; ++b) {
    const BranchLayers& branch = model_->branches()[static_cast<std::size_t>(b)];
    const Slot s = slot(b);
    k.layer_norm(s.x, 1, e, branch.ln_f.gamma, branch.ln_f.beta, branch.ln_f.eps, s.h);
    float* out = logits_ + static_cast<std::size_t>(b) * count;
    heads[b] = product_of(branch.head, s.h, 1, {s.q8, s.scales}, out);
    logits->branch[b] = out;
  }
  run_batch(heads, branches, 1);
  ++position_;
  return Status::success();
}

}  // namespace t2mx::gpt
