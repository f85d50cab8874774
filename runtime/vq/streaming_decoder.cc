// Token-by-token VQ decoding whose frames equal the whole-sequence decode (see
// streaming_decoder.h).
#include "runtime/vq/streaming_decoder.h"

#include <cstring>
#include <new>

#include "runtime/core/half.h"
#include "runtime/kernels/int8_layer_spec.h"
#include "runtime/kernels/xnnpack/f32_convolution.h"
#include "runtime/kernels/xnnpack/xnnpack_memory.h"
#include "runtime/model/tensor_view.h"

namespace t2mx::vq {
namespace {

// Right / left zero frames of a conv with total padding 2 * padding (kernel 3: 2 * dilation).
void split_padding(const fb::VqDecoder& d, int padding, int* left, int* right) {
  if (d.padding_mode() == fb::PaddingMode::CAUSAL) {
    const int keep = static_cast<int>(d.lookahead_frames());
    *right = keep < padding ? keep : padding;
  } else {
    *right = padding;
  }
  *left = 2 * padding - *right;
}

Result<int> add_conv(std::vector<DecoderConv>* convs, const fb::VqDecoder& d, const fb::Conv1d* c,
                     int in, int out, int kernel, int dilation, DecoderBackend backend) {
  int left = 0, right = 0;
  split_padding(d, static_cast<int>(c->padding()), &left, &right);
  T2MX_ASSIGN_OR_RETURN(DecoderConv conv,
                        DecoderConv::create(*c, in, out, kernel, dilation, left, right, backend));
  convs->push_back(std::move(conv));
  return static_cast<int>(convs->size()) - 1;
}

std::size_t align64(std::size_t n) {
  return (n + 63) / 64 * 64;
}

void relu(float* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) x[i] = x[i] > 0.0f ? x[i] : 0.0f;
}

kernels::xnnpack::F32Conv1dSpec xnnpack_spec(const DecoderConv& c) {
  kernels::xnnpack::F32Conv1dSpec spec;
  spec.in_channels = c.in();
  spec.out_channels = c.out();
  spec.kernel_size = c.kernel();
  spec.dilation = c.dilation();
  spec.weights = c.xnnpack_weights();
  spec.bias = c.bias();
  return spec;
}

// Input rows a conv's history holds when each push brings at most `rows_in`.
int history_capacity(const DecoderConv& c, int rows_in) {
  return c.span() - 1 + rows_in;
}

// One session's XNNPACK operator for `c`, made and set up in the open arena scope (or, measuring,
// on the heap) over x [capacity][in] -> y [rows_in][out].
Result<kernels::xnnpack::XnnpackF32Convolution> make_xnnpack_conv(const DecoderConv& c,
                                                                  const float* x, int rows_in,
                                                                  float* y,
                                                                  platform::ThreadPool* pool) {
  T2MX_ASSIGN_OR_RETURN(kernels::xnnpack::XnnpackF32Convolution op,
                        kernels::xnnpack::XnnpackF32Convolution::create(xnnpack_spec(c)));
  T2MX_RETURN_IF_ERROR(op.setup(x, history_capacity(c, rows_in), y, pool));
  return op;
}

// What XNNPACK allocates for one session's operator of `c` (see xnnpack_memory.h: a measuring
// scope around a probe made exactly as StreamingDecoder::create makes it).
Result<std::size_t> measure_xnnpack_conv(const DecoderConv& c, int rows_in) {
  std::vector<float> x(static_cast<std::size_t>(history_capacity(c, rows_in)) * c.in());
  std::vector<float> y(static_cast<std::size_t>(rows_in) * c.out());
  kernels::xnnpack::XnnpackArenaScope measure(nullptr, 0);
  T2MX_ASSIGN_OR_RETURN(kernels::xnnpack::XnnpackF32Convolution probe,
                        make_xnnpack_conv(c, x.data(), rows_in, y.data(), nullptr));
  return measure.plan_bytes();
}

}  // namespace

std::size_t DecoderModel::prepared_bytes() const {
  std::size_t n = 0;
  for (const DecoderConv& c : convs_) n += c.prepared_bytes();
  return n;
}

Result<DecoderModel> DecoderModel::prepare(const fb::Modality& m, DecoderBackend backend) {
  if (backend == DecoderBackend::kXnnpack) {
    T2MX_RETURN_IF_ERROR(kernels::xnnpack::require_routed_xnnpack_memory());
  }
  DecoderModel model;
  model.backend_ = backend;
  const fb::VqDecoder& d = *m.decoder();
  model.feature_dim_ = static_cast<int>(m.feature_dim());
  model.code_dim_ = static_cast<int>(m.code_dim());
  model.codebook_size_ = static_cast<int>(m.codebook_size());
  model.frames_per_token_ = 1 << d.down_t();
  const model::TensorView codebook = model::view_of(m.codebook());
  model.codebook_dtype_ = codebook.dtype;
  model.codebook_ = codebook.data;
  model.mean_ = model::view_of(m.mean()).as<float>();
  model.std_ = model::view_of(m.std()).as<float>();
  const int w = static_cast<int>(d.width());
  using Kind = DecoderOp::Kind;
  int rate = 1;
  T2MX_ASSIGN_OR_RETURN(int conv_in,
                        add_conv(&model.convs_, d, d.conv_in(), model.code_dim_, w, 3, 1, backend));
  model.ops_.push_back({Kind::kConv, conv_in, -1, model.code_dim_, rate});
  model.ops_.push_back({Kind::kRelu, -1, -1, w, rate});
  for (const fb::UpStage* stage : *d.stages()) {
    for (flatbuffers::uoffset_t b = 0; b < stage->res_blocks()->size(); ++b) {
      const fb::ResBlock* r = stage->res_blocks()->Get(b);
      const int dilation = static_cast<int>(d.dilations()->Get(b));
      T2MX_ASSIGN_OR_RETURN(int c1,
                            add_conv(&model.convs_, d, r->conv1(), w, w, 3, dilation, backend));
      T2MX_ASSIGN_OR_RETURN(int c2, add_conv(&model.convs_, d, r->conv2(), w, w, 1, 1, backend));
      model.ops_.push_back({Kind::kResBlock, c1, c2, w, rate});
    }
    model.ops_.push_back({Kind::kUpsample2, -1, -1, w, rate});
    rate *= 2;
    T2MX_ASSIGN_OR_RETURN(int c, add_conv(&model.convs_, d, stage->conv(), w, w, 3, 1, backend));
    model.ops_.push_back({Kind::kConv, c, -1, w, rate});
  }
  T2MX_ASSIGN_OR_RETURN(int mid, add_conv(&model.convs_, d, d.conv_mid(), w, w, 3, 1, backend));
  model.ops_.push_back({Kind::kConv, mid, -1, w, rate});
  model.ops_.push_back({Kind::kRelu, -1, -1, w, rate});
  T2MX_ASSIGN_OR_RETURN(
      int out, add_conv(&model.convs_, d, d.conv_out(), w, model.feature_dim_, 3, 1, backend));
  model.ops_.push_back({Kind::kConv, out, -1, w, rate});
  // Look-ahead in frames: each conv's right padding at its rate, scaled to output frames.
  for (const DecoderOp& op : model.ops_) {
    if (op.kind == Kind::kConv || op.kind == Kind::kResBlock) {
      model.lookahead_frames_ += model.convs_[static_cast<std::size_t>(op.conv)].right() *
                                 (model.frames_per_token_ / op.rate);
    }
  }
  if (backend == DecoderBackend::kXnnpack) {
    model.xnnpack_bytes_.assign(model.convs_.size(), 0);
    for (const DecoderOp& op : model.ops_) {
      for (int index : {op.conv, op.conv2}) {
        if (index < 0) continue;
        T2MX_ASSIGN_OR_RETURN(
            model.xnnpack_bytes_[static_cast<std::size_t>(index)],
            measure_xnnpack_conv(model.convs_[static_cast<std::size_t>(index)], op.rate));
      }
    }
  }
  return model;
}

void DecoderModel::code_vector(int id, float* out) const {
  const std::size_t at = static_cast<std::size_t>(id) * code_dim_;
  if (codebook_dtype_ == fb::DType::FP16) {
    const auto* h = static_cast<const std::uint16_t*>(codebook_) + at;
    for (int i = 0; i < code_dim_; ++i) out[i] = half_to_float(h[i]);
  } else {
    std::memcpy(out, static_cast<const float*>(codebook_) + at, sizeof(float) * code_dim_);
  }
}

// One conv's input history (quantized rows or fp32 rows) for input indices
// [start, start + rows), and its output rows of one push.
struct StreamingDecoder::ConvState {
  std::int8_t* q = nullptr;
  float* scales = nullptr;
  float* xf = nullptr;
  float* out = nullptr;
  int capacity = 0;  // rows the history holds
  int start = 0, rows = 0, produced = 0;
  // XNNPACK backend: this session's operator over the whole history -> out.
  kernels::xnnpack::XnnpackF32Convolution* xnn = nullptr;
};

// Buffers of an op besides its convs': a residual block's pending inputs (the skip path) and
// its intermediate rows; an upsampling's output.
struct StreamingDecoder::OpState {
  float* skip = nullptr;  // ResBlock: inputs whose output is not out yet, [pending][width]
  int pending = 0;
  float* a = nullptr;    // ResBlock: relu(x) of one push; Upsample2: the doubled rows
  float* sum = nullptr;  // ResBlock: x + conv2(...) of one push
};

namespace {

// The memory of a decoder state, laid out in one walk; `base` null only counts.
struct StateLayout {
  std::uint8_t* base = nullptr;
  std::size_t used = 0;
  template <typename T>
  T* take(std::size_t count) {
    T* p = base == nullptr ? nullptr : reinterpret_cast<T*>(base + used);
    used += align64(sizeof(T) * count);
    return p;
  }
};

// One conv's buffers in the layout (see ConvState).
struct ConvBuffers {
  std::int8_t* q = nullptr;
  float* scales = nullptr;
  float* xf = nullptr;
  float* out = nullptr;
  int capacity = 0;
  void* operator_slot = nullptr;   // XNNPACK backend: the operator object
  std::uint8_t* region = nullptr;  // and the memory XNNPACK makes it in
  std::size_t region_bytes = 0;
};

// One op's own buffers (see OpState).
struct OpBuffers {
  float* skip = nullptr;
  float* a = nullptr;
  float* sum = nullptr;
};

// The buffers every op shares, after the last op's.
struct SharedBuffers {
  float* tap_scratch = nullptr;  // the widest conv output a push makes
  float* code = nullptr;         // a token's code vector
};

// The memory of a decoder state, laid out in one walk (state_bytes counts it, create binds it):
// per op its buffers, per conv its history, output and, for the XNNPACK backend, the operator
// and the region XNNPACK allocates it in; then the shared buffers, which it returns.
template <typename ConvFn, typename OpFn>
SharedBuffers lay_out_state(const DecoderModel& model, StateLayout* l, ConvFn on_conv, OpFn on_op) {
  std::size_t widest = static_cast<std::size_t>(model.code_dim());
  for (std::size_t i = 0; i < model.ops().size(); ++i) {
    const DecoderOp& op = model.ops()[i];
    const std::size_t chunk = static_cast<std::size_t>(op.rate);  // rows per push at this op
    const std::size_t w = static_cast<std::size_t>(op.width);
    const auto conv_buffers = [&](int index) {
      const DecoderConv& c = model.convs()[static_cast<std::size_t>(index)];
      const std::size_t capacity = static_cast<std::size_t>(history_capacity(c, op.rate));
      ConvBuffers b;
      b.capacity = static_cast<int>(capacity);
      if (c.int8()) {
        b.q = l->template take<std::int8_t>(capacity * c.in() + kernels::kInt8InputPaddingBytes);
        b.scales = l->template take<float>(capacity);
      } else {
        b.xf = l->template take<float>(capacity * c.in());
      }
      b.out = l->template take<float>(chunk * c.out());
      if (c.xnnpack()) {
        b.operator_slot = l->template take<kernels::xnnpack::XnnpackF32Convolution>(1);
        b.region_bytes = model.xnnpack_operator_bytes(index);
        b.region = l->template take<std::uint8_t>(b.region_bytes);
      }
      widest = std::max(widest, chunk * c.out());
      on_conv(index, op.rate, b);
    };
    OpBuffers ob;
    switch (op.kind) {
      case DecoderOp::Kind::kConv:
        conv_buffers(op.conv);
        break;
      case DecoderOp::Kind::kResBlock: {
        conv_buffers(op.conv);
        conv_buffers(op.conv2);
        const DecoderConv& c1 = model.convs()[static_cast<std::size_t>(op.conv)];
        ob.skip = l->template take<float>((static_cast<std::size_t>(c1.right()) + chunk) * w);
        ob.a = l->template take<float>(chunk * w);    // relu(x)
        ob.sum = l->template take<float>(chunk * w);  // x + conv2(...)
        break;
      }
      case DecoderOp::Kind::kUpsample2:
        ob.a = l->template take<float>(2 * chunk * w);
        break;
      case DecoderOp::Kind::kRelu:
        break;
    }
    on_op(i, ob);
  }
  SharedBuffers shared;
  shared.tap_scratch = l->template take<float>(widest);
  shared.code = l->template take<float>(static_cast<std::size_t>(model.code_dim()));
  return shared;
}

}  // namespace

std::size_t StreamingDecoder::state_bytes(const DecoderModel& model) {
  StateLayout l;
  l.take<ConvState>(model.convs().size());
  l.take<OpState>(model.ops().size());
  lay_out_state(
      model, &l, [](int, int, const ConvBuffers&) {}, [](std::size_t, const OpBuffers&) {});
  return l.used;
}

Result<StreamingDecoder> StreamingDecoder::create(const DecoderModel& model, void* memory,
                                                  std::size_t bytes, platform::ThreadPool* pool) {
  if (memory == nullptr || reinterpret_cast<std::uintptr_t>(memory) % 64 != 0) {
    return Status::error(StatusCode::kInvalidArgument,
                         "decoder memory: null or not 64-byte aligned");
  }
  if (bytes < state_bytes(model)) {
    return Status::error(StatusCode::kArenaExhausted, "decoder memory: %zu bytes, needs %zu", bytes,
                         state_bytes(model));
  }
  StreamingDecoder d;
  d.model_ = &model;
  d.pool_ = pool;
  StateLayout l{static_cast<std::uint8_t*>(memory), 0};
  d.convs_ = l.take<ConvState>(model.convs().size());
  d.ops_ = l.take<OpState>(model.ops().size());
  Status made;
  const SharedBuffers shared = lay_out_state(
      model, &l,
      [&](int index, int rows_in, const ConvBuffers& b) {
        ConvState& cs = d.convs_[index];
        cs = ConvState{};
        cs.q = b.q;
        cs.scales = b.scales;
        cs.xf = b.xf;
        cs.out = b.out;
        cs.capacity = b.capacity;
        if (b.operator_slot == nullptr || !made.is_ok()) return;
        // This session's operator, wholly in its region of the state (no heap, no delete).
        const DecoderConv& c = model.convs()[static_cast<std::size_t>(index)];
        std::memset(cs.xf, 0, sizeof(float) * static_cast<std::size_t>(b.capacity) * c.in());
        kernels::xnnpack::XnnpackArenaScope scope(b.region, b.region_bytes);
        Result<kernels::xnnpack::XnnpackF32Convolution> op =
            make_xnnpack_conv(c, cs.xf, rows_in, cs.out, pool);
        if (!op.ok()) {
          made = op.status().with_context("decoder conv %d (xnnpack, %zu bytes planned)", index,
                                          b.region_bytes);
          return;
        }
        cs.xnn =
            new (b.operator_slot) kernels::xnnpack::XnnpackF32Convolution(std::move(op).value());
      },
      [&](std::size_t i, const OpBuffers& b) {
        OpState& s = d.ops_[i];
        s = OpState{};
        s.skip = b.skip;
        s.a = b.a;
        s.sum = b.sum;
      });
  T2MX_RETURN_IF_ERROR(made);
  d.tap_scratch_ = shared.tap_scratch;
  d.code_ = shared.code;
  d.reset();
  return d;
}

void StreamingDecoder::reset() {
  tokens_ = released_ = 0;
  finished_ = false;
  for (std::size_t i = 0; i < model_->convs().size(); ++i) {
    const DecoderConv& c = model_->convs()[i];
    ConvState& s = convs_[i];
    // The zero frames before the motion are in the history from the start.
    s.start = -c.left();
    s.rows = c.left();
    s.produced = 0;
    if (c.int8()) {
      c.pad(c.left(), s.q, s.scales);
    } else {
      std::memset(s.xf, 0, sizeof(float) * static_cast<std::size_t>(c.left()) * c.in());
    }
  }
  for (std::size_t i = 0; i < model_->ops().size(); ++i) ops_[i].pending = 0;
}

namespace {

// Appends `n` rows (null: zero padding frames) to a conv's history and computes the outputs
// that became final; returns how many (in s.out).
template <typename State>
int conv_push(const DecoderConv& c, State& s, const float* rows, int n, float* tap_scratch,
              platform::ThreadPool* pool) {
  // Drop the rows no future output reads: outputs from `produced` on read inputs from
  // produced - left on.
  const int keep_from = s.produced - c.left();
  const int drop = keep_from - s.start;
  if (drop > 0) {
    const int kept = s.rows - drop;
    if (c.int8()) {
      std::memmove(s.q, s.q + static_cast<std::size_t>(drop) * c.in(),
                   static_cast<std::size_t>(kept) * c.in());
      std::memmove(s.scales, s.scales + drop, sizeof(float) * static_cast<std::size_t>(kept));
    } else {
      std::memmove(s.xf, s.xf + static_cast<std::size_t>(drop) * c.in(),
                   sizeof(float) * static_cast<std::size_t>(kept) * c.in());
    }
    s.start += drop;
    s.rows = kept;
  }
  const std::size_t at = static_cast<std::size_t>(s.rows);
  if (c.int8()) {
    if (rows == nullptr) {
      c.pad(n, s.q + at * c.in(), s.scales + at);
    } else {
      c.quantize(rows, n, s.q + at * c.in(), s.scales + at);
    }
  } else if (rows == nullptr) {
    std::memset(s.xf + at * c.in(), 0, sizeof(float) * static_cast<std::size_t>(n) * c.in());
  } else {
    std::memcpy(s.xf + at * c.in(), rows, sizeof(float) * static_cast<std::size_t>(n) * c.in());
  }
  s.rows += n;
  const int ready = s.start + s.rows - c.right() - s.produced;
  if (ready <= 0) return 0;
  const std::size_t first = static_cast<std::size_t>(s.produced - c.left() - s.start);
  if (s.xnn != nullptr) {
    // The operator is bound to the whole history (first is 0: the rows before were dropped);
    // outputs past `ready` read rows not yet in and are dropped.
    (void)s.xnn->run(pool);
    s.produced += ready;
    return ready;
  }
  c.run(c.int8() ? s.q + first * c.in() : nullptr, c.int8() ? s.scales + first : nullptr,
        c.int8() ? nullptr : s.xf + first * c.in(), ready, s.out, tap_scratch);
  s.produced += ready;
  return ready;
}

}  // namespace

void StreamingDecoder::emit(const float* rows, int n, FrameSink sink, void* context) {
  released_ += n;
  if (sink != nullptr) sink(context, rows, n);
}

// Feeds `n` rows (null: zero padding frames, for a conv or residual op's own flush) into op `i`
// and everything after it.
void StreamingDecoder::push_rows(int i, const float* rows, int n, FrameSink sink, void* context) {
  const std::vector<DecoderOp>& ops = model_->ops();
  if (i == static_cast<int>(ops.size())) {
    emit(rows, n, sink, context);
    return;
  }
  const DecoderOp& op = ops[static_cast<std::size_t>(i)];
  const std::size_t w = static_cast<std::size_t>(op.width);
  OpState& s = ops_[i];
  switch (op.kind) {
    case DecoderOp::Kind::kConv: {
      const DecoderConv& c = model_->convs()[static_cast<std::size_t>(op.conv)];
      ConvState& cs = convs_[op.conv];
      const int m = conv_push(c, cs, rows, n, tap_scratch_, pool_);
      if (m > 0) push_rows(i + 1, cs.out, m, sink, context);
      break;
    }
    case DecoderOp::Kind::kRelu:
      // In place: the rows are the previous op's output of this push, not needed again.
      relu(const_cast<float*>(rows), static_cast<std::size_t>(n) * w);
      push_rows(i + 1, rows, n, sink, context);
      break;
    case DecoderOp::Kind::kResBlock: {
      // x + conv2(relu(conv1(relu(x)))): x waits in `skip` until its output is final.
      const DecoderConv& c1 = model_->convs()[static_cast<std::size_t>(op.conv)];
      const DecoderConv& c2 = model_->convs()[static_cast<std::size_t>(op.conv2)];
      const float* a = nullptr;
      if (rows != nullptr) {
        std::memcpy(s.skip + static_cast<std::size_t>(s.pending) * w, rows,
                    sizeof(float) * static_cast<std::size_t>(n) * w);
        s.pending += n;
        for (std::size_t k = 0; k < static_cast<std::size_t>(n) * w; ++k) {
          s.a[k] = rows[k] > 0.0f ? rows[k] : 0.0f;
        }
        a = s.a;
      }
      ConvState& cs1 = convs_[op.conv];
      const int m1 = conv_push(c1, cs1, a, n, tap_scratch_, pool_);
      if (m1 == 0) break;
      relu(cs1.out, static_cast<std::size_t>(m1) * w);
      ConvState& cs2 = convs_[op.conv2];
      const int m2 = conv_push(c2, cs2, cs1.out, m1, tap_scratch_, pool_);
      const std::size_t done = static_cast<std::size_t>(m2) * w;
      for (std::size_t k = 0; k < done; ++k) s.sum[k] = s.skip[k] + cs2.out[k];
      s.pending -= m2;
      std::memmove(s.skip, s.skip + done, sizeof(float) * static_cast<std::size_t>(s.pending) * w);
      push_rows(i + 1, s.sum, m2, sink, context);
      break;
    }
    case DecoderOp::Kind::kUpsample2:
      for (int r = 0; r < n; ++r) {
        const float* src = rows + static_cast<std::size_t>(r) * w;
        std::memcpy(s.a + static_cast<std::size_t>(2 * r) * w, src, sizeof(float) * w);
        std::memcpy(s.a + static_cast<std::size_t>(2 * r + 1) * w, src, sizeof(float) * w);
      }
      push_rows(i + 1, s.a, 2 * n, sink, context);
      break;
  }
}

Status StreamingDecoder::push(int token, FrameSink sink, void* context) {
  if (finished_) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "decoder: push after finish (reset first)");
  }
  if (token < 0 || token >= model_->codebook_size()) {
    return Status::error(StatusCode::kInvalidArgument, "decoder: token %d outside [0, %d)", token,
                         model_->codebook_size());
  }
  model_->code_vector(token, code_);
  ++tokens_;
  push_rows(0, code_, 1, sink, context);
  return Status::success();
}

Status StreamingDecoder::finish(FrameSink sink, void* context) {
  if (finished_) return Status::error(StatusCode::kFailedPrecondition, "decoder: finished twice");
  finished_ = true;
  // Each op in order gets the zero frames after the motion, one at a time, so no push at an op
  // of rate r carries more than r rows (what the buffers hold).
  const std::vector<DecoderOp>& ops = model_->ops();
  for (std::size_t i = 0; i < ops.size(); ++i) {
    if (ops[i].kind != DecoderOp::Kind::kConv && ops[i].kind != DecoderOp::Kind::kResBlock)
      continue;
    const int right = model_->convs()[static_cast<std::size_t>(ops[i].conv)].right();
    for (int z = 0; z < right; ++z) push_rows(static_cast<int>(i), nullptr, 1, sink, context);
  }
  return Status::success();
}

Result<std::vector<float>> reference_decode(const DecoderModel& model, const int* tokens, int count,
                                            ConvObserver* observer) {
  if (count <= 0) return Status::error(StatusCode::kInvalidArgument, "reference_decode: no tokens");
  std::vector<float> x(static_cast<std::size_t>(count) * model.code_dim());
  for (int t = 0; t < count; ++t) {
    if (tokens[t] < 0 || tokens[t] >= model.codebook_size()) {
      return Status::error(StatusCode::kInvalidArgument, "reference_decode: token %d", tokens[t]);
    }
    model.code_vector(tokens[t], x.data() + static_cast<std::size_t>(t) * model.code_dim());
  }
  int frames = count;
  // One conv over the whole sequence: explicit zero frames around it.
  const auto conv = [&](int index, const std::vector<float>& in) {
    const DecoderConv& c = model.convs()[static_cast<std::size_t>(index)];
    const int padded = frames + c.span() - 1;
    std::vector<float> xf(static_cast<std::size_t>(padded) * c.in(), 0.0f);
    std::memcpy(xf.data() + static_cast<std::size_t>(c.left()) * c.in(), in.data(),
                sizeof(float) * in.size());
    std::vector<std::int8_t> q(static_cast<std::size_t>(padded) * c.in() +
                               kernels::kInt8InputPaddingBytes);
    std::vector<float> scales(static_cast<std::size_t>(padded));
    c.quantize(xf.data(), padded, q.data(), scales.data(), /*reference=*/true);
    std::vector<float> y(static_cast<std::size_t>(frames) * c.out()), scratch(y.size());
    c.run(q.data(), scales.data(), xf.data(), frames, y.data(), scratch.data(), /*reference=*/true);
    if (observer != nullptr) observer->on_conv(index, xf.data(), frames, y.data());
    return y;
  };
  for (const DecoderOp& op : model.ops()) {
    switch (op.kind) {
      case DecoderOp::Kind::kConv:
        x = conv(op.conv, x);
        break;
      case DecoderOp::Kind::kRelu:
        relu(x.data(), x.size());
        break;
      case DecoderOp::Kind::kResBlock: {
        std::vector<float> a = x;
        relu(a.data(), a.size());
        std::vector<float> h = conv(op.conv, a);
        relu(h.data(), h.size());
        const std::vector<float> y = conv(op.conv2, h);
        for (std::size_t k = 0; k < x.size(); ++k) x[k] = x[k] + y[k];
        break;
      }
      case DecoderOp::Kind::kUpsample2: {
        const std::size_t w = static_cast<std::size_t>(op.width);
        std::vector<float> up(x.size() * 2);
        for (int r = 0; r < frames; ++r) {
          std::memcpy(up.data() + static_cast<std::size_t>(2 * r) * w,
                      x.data() + static_cast<std::size_t>(r) * w, sizeof(float) * w);
          std::memcpy(up.data() + static_cast<std::size_t>(2 * r + 1) * w,
                      x.data() + static_cast<std::size_t>(r) * w, sizeof(float) * w);
        }
        x = std::move(up);
        frames *= 2;
        break;
      }
    }
  }
  return x;
}

}  // namespace t2mx::vq
