// The streaming session (see motion_session.h).
#include "runtime/session/motion_session.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/motion/end_settle.h"
#include "runtime/motion/feature_layout.h"
#include "runtime/motion/resample.h"

namespace t2mx::session {
namespace {

constexpr std::size_t align64(std::size_t n) {
  return (n + 63) / 64 * 64;
}

// The most body tokens a continuation can feed back (the history ring's size).
constexpr int kMaxHistoryTokens = 64;

constexpr fb::ModalityKind kPartKinds[kParts] = {fb::ModalityKind::BODY, fb::ModalityKind::HAND,
                                                 fb::ModalityKind::FACE};
constexpr int kPartFeatureDims[kParts] = {motion::kBodyFeatureDim, motion::kHandFeatureDim,
                                          motion::kFaceFeatureDim};

// Frames a part may hold before every part has released them: the spread of the decoders'
// look-aheads plus what one push or the final flush adds.
// A HumanML3D body turns 20 fps decoder rows into 30 fps rows: 3 / 2 as many, and the
// stream's own tail at the end.
int ring_frames_of(const MotionModel& m) {
  const int decoder_rows = m.max_lookahead_frames() + 2 * m.frames_per_token();
  if (!m.humanml3d_body()) return decoder_rows;
  return decoder_rows * 3 / 2 + 1 + motion::Humanml3dBodyStream::kMaxRowsPerFinish;
}

int release_bound_of(const MotionModel& m) {
  return ring_frames_of(m);
}

// A second of frames beyond two steps' worth: room for an app that takes frames per video frame.
int queue_frames_of(const MotionModel& m) {
  return 2 * release_bound_of(m) + m.fps();
}

struct Layout {
  std::size_t gpt = 0;
  std::size_t state[kParts] = {};
  std::size_t ring[kParts] = {};
  std::size_t queue = 0;
  std::size_t history = 0;
  std::size_t total() const {
    std::size_t t = gpt + queue + history;
    for (int p = 0; p < kParts; ++p) t += state[p] + ring[p];
    return t;
  }
};

Layout layout_of(const MotionModel& m) {
  Layout l;
  l.gpt = align64(gpt::GptSession::required_bytes(m.gpt()));
  for (int p = 0; p < kParts; ++p) {
    const vq::DecoderModel* d = m.decoder(static_cast<Part>(p));
    if (d == nullptr) continue;
    l.state[p] = align64(vq::StreamingDecoder::state_bytes(*d));
    const int row_dim = p == 0 && m.humanml3d_body() ? motion::kBodyFeatureDim : d->feature_dim();
    l.ring[p] = align64(static_cast<std::size_t>(ring_frames_of(m)) * row_dim * sizeof(float));
  }
  l.queue = align64(static_cast<std::size_t>(queue_frames_of(m)) * sizeof(motion::SmplxFrame));
  l.history = align64(kMaxHistoryTokens * sizeof(int));
  return l;
}

Status check_skeleton(const MotionModel& model, const motion::Skeleton* skeleton) {
  if (model.has_skeleton() || skeleton != nullptr) return Status::success();
  return Status::error(StatusCode::kFailedPrecondition,
                       "the model records no canonical skeleton (canonical_rest_joints) and "
                       "none was given (e.g. a rig's rest skeleton)");
}

}  // namespace

std::size_t MotionModel::decoder_prepared_bytes() const {
  std::size_t n = 0;
  for (const auto& d : decoders_) n += d ? d->prepared_bytes() : 0;
  return n;
}

Result<std::unique_ptr<MotionModel>> MotionModel::prepare(const model::Model& model,
                                                          const motion::Skeleton* skeleton,
                                                          const MotionModelOptions& options) {
  std::unique_ptr<MotionModel> m(new MotionModel());
  m->decoder_backend_ = options.decoder_backend;
  T2MX_ASSIGN_OR_RETURN(m->gpt_, gpt::GptModel::prepare(model));
  const fb::Model& file = model.file();
  m->decoder_fps_ = static_cast<int>(file.fps());
  m->frames_per_token_ = static_cast<int>(file.downsampling());
  for (int p = 0; p < kParts; ++p) {
    const fb::Modality* modality = model.modality(kPartKinds[p]);
    if (modality == nullptr) continue;
    const char* name = fb::EnumNameModalityKind(kPartKinds[p]);
    const bool humanml3d = p == 0 && modality->feature_layout() == fb::FeatureLayout::HUMANML3D_263;
    if (modality->feature_layout() != fb::FeatureLayout::T2MX && !humanml3d) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "modality %s: feature layout %s is not assembled by the session "
                           "(T2MX, or HUMANML3D_263 for the body)",
                           name, fb::EnumNameFeatureLayout(modality->feature_layout()));
    }
    if (humanml3d && file.fps() != static_cast<std::uint32_t>(motion::kHumanMl3dFps)) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "modality body: HumanML3D features at %u fps, expected %g", file.fps(),
                           static_cast<double>(motion::kHumanMl3dFps));
    }
    m->humanml3d_body_ = m->humanml3d_body_ || humanml3d;
    Result<vq::DecoderModel> decoder =
        vq::DecoderModel::prepare(*modality, options.decoder_backend);
    if (!decoder.ok()) return decoder.status().with_context("%s", name);
    const int expected_dim = humanml3d ? motion::kHumanMl3dDim : kPartFeatureDims[p];
    if (decoder->feature_dim() != expected_dim ||
        decoder->frames_per_token() != m->frames_per_token_) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "modality %s: %d features at %d frames per token, expected %d at %d",
                           name, decoder->feature_dim(), decoder->frames_per_token(), expected_dim,
                           m->frames_per_token_);
    }
    if (m->gpt_->branch_index(kPartKinds[p]) < 0) {
      return Status::error(StatusCode::kFailedPrecondition,
                           "modality %s has a decoder but no GPT branch predicts it", name);
    }
    if (decoder->lookahead_frames() > m->max_lookahead_) {
      m->max_lookahead_ = decoder->lookahead_frames();
    }
    m->decoders_[p].emplace(std::move(decoder).value());
  }
  if (!m->decoders_[0]) {
    return Status::error(StatusCode::kFailedPrecondition, "the model has no body modality");
  }
  if (m->humanml3d_body_ && (m->decoders_[1] || m->decoders_[2])) {
    // Their 30 fps frames would not line up with the 20 fps body's before it is mapped.
    return Status::error(StatusCode::kFailedPrecondition,
                         "a HumanML3D body goes alone (T2M-GPT): this model also has %s",
                         m->decoders_[1] ? "hand" : "face");
  }
  m->fps_ = m->humanml3d_body_ ? static_cast<int>(motion::kFeatureFps) : m->decoder_fps_;
  if (const auto* joints = file.canonical_rest_joints()) {
    std::memcpy(&m->skeleton_.rest_joints[0][0], joints->data(), sizeof(m->skeleton_.rest_joints));
    m->has_skeleton_ = true;
  } else if (skeleton != nullptr) {
    m->skeleton_ = *skeleton;
    m->has_skeleton_ = true;
  }
  return m;
}

Status validate_session_options(const SessionOptions& options) {
  T2MX_RETURN_IF_ERROR(gpt::validate_sampling_options(options.sampling));
  if (!std::isfinite(options.target_seconds) || options.target_seconds < 0.0f) {
    return Status::error(StatusCode::kInvalidArgument,
                         "target_seconds = %g, expected a finite value >= 0 (0: no target)",
                         static_cast<double>(options.target_seconds));
  }
  if (options.seam_blend_frames < 0 || options.seam_blend_frames > 60) {
    return Status::error(StatusCode::kInvalidArgument, "seam_blend_frames = %d, expected 0..60",
                         options.seam_blend_frames);
  }
  if (options.end_settle_frames < 0 || options.end_settle_frames > 60) {
    return Status::error(StatusCode::kInvalidArgument, "end_settle_frames = %d, expected 0..60",
                         options.end_settle_frames);
  }
  if (options.history_tokens < 0 || options.history_tokens > kMaxHistoryTokens) {
    return Status::error(StatusCode::kInvalidArgument, "history_tokens = %d, expected 0..%d",
                         options.history_tokens, kMaxHistoryTokens);
  }
  return Status::success();
}

std::size_t MotionSession::required_bytes(const MotionModel& model) {
  return layout_of(model).total();
}

Result<MotionSession> MotionSession::create(const MotionModel& model, void* buffer,
                                            std::size_t bytes, platform::ThreadPool* pool,
                                            const motion::Skeleton* skeleton) {
  const std::size_t need = required_bytes(model);
  if (bytes < need) {
    return Status::error(StatusCode::kInvalidArgument,
                         "buffer: %zu bytes, a session of this model needs %zu", bytes, need);
  }
  T2MX_ASSIGN_OR_RETURN(arena::Arena arena, arena::Arena::wrap(buffer, bytes, kAlignment));
  return bind(model, std::move(arena), pool, skeleton);
}

Result<MotionSession> MotionSession::create(const MotionModel& model, platform::ThreadPool* pool,
                                            const motion::Skeleton* skeleton) {
  T2MX_RETURN_IF_ERROR(check_skeleton(model, skeleton));
  T2MX_ASSIGN_OR_RETURN(arena::Arena arena,
                        arena::Arena::allocate(required_bytes(model), kAlignment));
  return bind(model, std::move(arena), pool, skeleton);
}

Result<MotionSession> MotionSession::bind(const MotionModel& model, arena::Arena arena,
                                          platform::ThreadPool* pool,
                                          const motion::Skeleton* skeleton) {
  T2MX_RETURN_IF_ERROR(check_skeleton(model, skeleton));
  if (gpt::GptSession::required_alignment(model.gpt()) > kAlignment) {
    return Status::error(StatusCode::kInternal, "the GPT session needs %zu-byte alignment",
                         gpt::GptSession::required_alignment(model.gpt()));
  }
  const Layout l = layout_of(model);
  MotionSession s;
  s.model_ = &model;
  s.arena_ = std::move(arena);
  std::uint8_t* at = s.arena_.base();
  T2MX_ASSIGN_OR_RETURN(gpt::GptSession gpt, gpt::GptSession::create(model.gpt(), at, l.gpt, pool));
  s.gpt_.emplace(std::move(gpt));
  at += l.gpt;
  s.ring_frames_ = ring_frames_of(model);
  for (int p = 0; p < kParts; ++p) {
    PartState& part = s.parts_[p];
    part.decoder = model.decoder(static_cast<Part>(p));
    if (part.decoder == nullptr) continue;
    T2MX_ASSIGN_OR_RETURN(vq::StreamingDecoder stream,
                          vq::StreamingDecoder::create(*part.decoder, at, l.state[p], pool));
    part.stream.emplace(std::move(stream));
    at += l.state[p];
    part.ring = reinterpret_cast<float*>(at);
    part.feature_dim = part.decoder->feature_dim();
    part.row_dim = part.feature_dim;
    if (p == 0 && model.humanml3d_body()) {
      part.humanml3d.emplace();
      part.row_dim = motion::kBodyFeatureDim;
    }
    at += l.ring[p];
  }
  s.queue_ = reinterpret_cast<motion::SmplxFrame*>(at);
  s.queue_capacity_ = queue_frames_of(model);
  at += l.queue;
  s.history_ = reinterpret_cast<int*>(at);
  s.history_capacity_ = kMaxHistoryTokens;
  s.assembler_.emplace(model.has_skeleton() ? model.skeleton() : *skeleton);
  s.reset();
  return s;
}

MotionSession::MotionSession(MotionSession&& other) noexcept {
  *this = std::move(other);
}

MotionSession& MotionSession::operator=(MotionSession&& other) noexcept {
  if (this == &other) return *this;
  model_ = other.model_;
  arena_ = std::move(other.arena_);
  gpt_ = std::move(other.gpt_);
  // The generator points at the session object it was made for: make it again for ours.
  generator_.reset();
  if (gpt_) generator_.emplace(&*gpt_);
  assembler_ = other.assembler_;
  for (int p = 0; p < kParts; ++p) parts_[p] = std::move(other.parts_[p]);
  sink_part_ = nullptr;
  ring_frames_ = other.ring_frames_;
  assembled_ = other.assembled_;
  queue_ = other.queue_;
  queue_capacity_ = other.queue_capacity_;
  queue_head_ = other.queue_head_;
  queued_ = other.queued_;
  history_ = other.history_;
  history_capacity_ = other.history_capacity_;
  motion_tokens_ = other.motion_tokens_;
  frames_made_ = other.frames_made_;
  last_frame_ = other.last_frame_;
  before_last_frame_ = other.before_last_frame_;
  seam_frame_ = other.seam_frame_;
  seam_previous_ = other.seam_previous_;
  blend_total_ = other.blend_total_;
  blend_done_ = other.blend_done_;
  end_settle_frames_ = other.end_settle_frames_;
  settle_from_ = other.settle_from_;
  settle_length_ = other.settle_length_;
  // A moved session's generator state does not survive the move: it restarts idle.
  running_ = false;
  begun_ = other.begun_ && !other.running_;
  other.model_ = nullptr;
  other.running_ = other.begun_ = false;
  other.generator_.reset();
  return *this;
}

MotionSession::~MotionSession() = default;

void MotionSession::reset() {
  running_ = begun_ = false;
  if (gpt_ && !generator_) generator_.emplace(&*gpt_);
  for (PartState& part : parts_) {
    if (part.stream) part.stream->reset();
    if (part.humanml3d) part.humanml3d->reset();
    part.released = part.skip = 0;
  }
  if (assembler_) assembler_->reset();
  assembled_ = 0;
  blend_total_ = blend_done_ = 0;
  settle_from_ = -1;
  queue_head_ = queued_ = 0;
  motion_tokens_ = frames_made_ = 0;
}

void MotionSession::cancel() {
  running_ = begun_ = false;
}

int MotionSession::step_release_bound() const {
  return model_ == nullptr ? 0 : release_bound_of(*model_);
}

Status MotionSession::begin(std::string_view text, const SessionOptions& options,
                            gpt::TextEncoding* info) {
  return start(text, options, info, false);
}

Status MotionSession::continue_with(std::string_view text, const SessionOptions& options,
                                    gpt::TextEncoding* info) {
  if (!begun_) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "continue_with: no motion to continue (begin() first; cancel() and "
                         "reset() end it)");
  }
  return start(text, options, info, true);
}

Status MotionSession::start(std::string_view text, const SessionOptions& options,
                            gpt::TextEncoding* info, bool continuing) {
  if (model_ == nullptr) {
    return Status::error(StatusCode::kFailedPrecondition, "the session was moved from");
  }
  T2MX_RETURN_IF_ERROR(validate_session_options(options));
  gpt::SamplingOptions sampling = options.sampling;
  if (options.target_seconds > 0.0f) {
    const double frames = static_cast<double>(options.target_seconds) * model_->decoder_fps();
    const double tokens = std::ceil(frames / model_->frames_per_token());
    const int target = tokens > model_->max_tokens() ? model_->max_tokens()
                                                     : static_cast<int>(tokens < 1 ? 1 : tokens);
    sampling.max_tokens = target;
    if (sampling.min_tokens < target * 3 / 4) sampling.min_tokens = target * 3 / 4;
  }
  // The history: the last body tokens of the motion so far, oldest first.
  int history[kMaxHistoryTokens];
  int count = 0;
  if (continuing) {
    count = options.history_tokens;
    if (count > motion_tokens_) count = motion_tokens_;
    if (count > model_->max_tokens() - 1) count = model_->max_tokens() - 1;
    for (int i = 0; i < count; ++i) {
      const int index = motion_tokens_ - count + i;
      history[i] = history_[index % history_capacity_];
    }
  }
  const bool decoders_open = continuing && running_;
  if (!continuing) reset();
  running_ = false;
  Status status = generator_->begin_after(text, sampling, options.seed, history, count, info);
  if (!status.is_ok()) {
    begun_ = false;
    return status;
  }
  if (continuing && !decoders_open) {
    // The last motion ended and its decoders flushed their tails. The body decodes its
    // history again from a fresh state (the frames it gives back were released already and
    // are skipped), so the new tokens' frames follow from the same decoder context; hand and
    // face histories are not kept: their decoders restart at the new tokens.
    for (PartState& part : parts_) {
      if (!part.stream) continue;
      part.stream->reset();
      part.released = assembled_;
      part.skip = 0;
    }
    PartState& body = parts_[0];
    body.skip = static_cast<long long>(count) * model_->frames_per_token();
    if (assembled_ > 0) {
      seam_frame_ = last_frame_;
      seam_previous_ = assembled_ > 1 ? before_last_frame_ : last_frame_;
      blend_total_ = options.seam_blend_frames;
      blend_done_ = 0;
    }
    sink_part_ = &body;
    for (int i = 0; i < count; ++i) {
      T2MX_RETURN_IF_ERROR(body.stream->push(history[i], &MotionSession::on_frames, this));
    }
  }
  end_settle_frames_ = options.end_settle_frames;
  settle_from_ = -1;
  begun_ = running_ = true;
  return Status::success();
}

void MotionSession::on_frames(void* context, const float* frames, int count) {
  auto* self = static_cast<MotionSession*>(context);
  PartState& part = *self->sink_part_;
  const float* mean = part.decoder->mean();
  const float* stddev = part.decoder->stddev();
  const int dim = part.feature_dim;
  static_assert(motion::kHumanMl3dDim >= motion::kBodyFeatureDim &&
                motion::kHumanMl3dDim >= motion::kHandFeatureDim &&
                motion::kHumanMl3dDim >= motion::kFaceFeatureDim);
  float raw[motion::kHumanMl3dDim];  // the widest decoder row
  for (int f = 0; f < count; ++f, frames += dim) {
    if (part.skip > 0) {  // re-decoded history: released before
      --part.skip;
      continue;
    }
    for (int c = 0; c < dim; ++c) raw[c] = frames[c] * stddev[c] + mean[c];
    if (!part.humanml3d) {
      self->store_row(&part, raw);
      continue;
    }
    const Status pushed = part.humanml3d->push(raw, &MotionSession::on_body_row, self);
    if (!pushed.is_ok() && self->sink_status_.is_ok()) self->sink_status_ = pushed;
  }
}

void MotionSession::on_body_row(void* context, const float* row) {
  auto* self = static_cast<MotionSession*>(context);
  self->store_row(&self->parts_[0], row);
}

void MotionSession::store_row(PartState* part, const float* row) {
  const long long index = part->released++;
  if (index - assembled_ >= ring_frames_) {
    if (sink_status_.is_ok()) {
      sink_status_ = Status::error(StatusCode::kInternal,
                                   "decoder ring overflow: frame %lld, %lld assembled, ring %d",
                                   index, assembled_, ring_frames_);
    }
    return;
  }
  std::memcpy(part->ring + (index % ring_frames_) * part->row_dim, row,
              static_cast<std::size_t>(part->row_dim) * sizeof(float));
}

Status MotionSession::assemble_ready() {
  T2MX_RETURN_IF_ERROR(sink_status_);
  for (;;) {
    for (const PartState& part : parts_) {
      if (part.stream && part.released <= assembled_) return Status::success();
    }
    if (queued_ >= queue_capacity_) {
      return Status::error(StatusCode::kInternal, "frame queue overflow (%d frames)", queued_);
    }
    const auto row = [&](const PartState& part) -> const float* {
      if (!part.stream) return nullptr;
      return part.ring + (assembled_ % ring_frames_) * part.row_dim;
    };
    motion::SmplxFrame* out = &queue_[(queue_head_ + queued_) % queue_capacity_];
    T2MX_RETURN_IF_ERROR(
        assembler_->assemble_frame(row(parts_[0]), row(parts_[1]), row(parts_[2]), out));
    if (blend_done_ < blend_total_) {
      // The old motion carried on at its last velocity, damped (at most 4 frames' worth of
      // travel), then smoothstep from it to the new motion.
      float carried = 0.0f, v = 1.0f;
      for (int i = 0; i <= blend_done_; ++i) carried += (v *= motion::kCarriedVelocity);
      motion::SmplxFrame old_motion, eased;
      motion::interpolate_frame(seam_previous_, seam_frame_, 1.0f + carried, &old_motion);
      const float x = static_cast<float>(blend_done_ + 1) / static_cast<float>(blend_total_ + 1);
      motion::interpolate_frame(old_motion, *out, x * x * (3.0f - 2.0f * x), &eased);
      *out = eased;
      ++blend_done_;
    }
    if (settle_from_ >= 0 && assembled_ >= settle_from_ && assembled_ > 1) {
      motion::settle_end_frame(before_last_frame_, last_frame_, *out,
                               static_cast<int>(assembled_ - settle_from_), settle_length_, out);
    }
    before_last_frame_ = last_frame_;
    last_frame_ = *out;
    ++assembled_;
    ++queued_;
    ++frames_made_;
  }
}

Status MotionSession::step(StepResult* result) {
  if (result == nullptr) return Status::error(StatusCode::kInvalidArgument, "result is null");
  *result = StepResult{};
  if (!running_) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "step: no motion is running (begin() first; it ended or was "
                         "cancelled)");
  }
  if (queue_free() < step_release_bound()) {
    return Status::error(StatusCode::kFailedPrecondition,
                         "step: the frame queue has %d free of %d frames, a step may add %d: "
                         "take frames first",
                         queue_free(), queue_capacity_, step_release_bound());
  }
  const int before = frames_made_;
  Status status = generator_->next(&result->tokens);
  if (status.is_ok()) {
    if (result->tokens.body_ended) {
      for (PartState& part : parts_) {
        if (!part.stream) continue;
        sink_part_ = &part;
        status = part.stream->finish(&MotionSession::on_frames, this);
        if (!status.is_ok()) break;
        if (part.humanml3d) part.humanml3d->finish(&MotionSession::on_body_row, this);
      }
      // Every frame left is released now: the last end_settle_frames_ of them settle, of those
      // not assembled yet (a frame the app may have taken never changes).
      long long final_frames = -1;
      for (const PartState& part : parts_) {
        if (part.stream && (final_frames < 0 || part.released < final_frames))
          final_frames = part.released;
      }
      if (end_settle_frames_ > 0 && final_frames > 0) {
        settle_from_ = std::max({0LL, final_frames - end_settle_frames_, assembled_});
        settle_length_ = static_cast<int>(final_frames - settle_from_);
      }
      running_ = false;
      result->motion_ended = true;
    } else {
      const int tokens[kParts] = {result->tokens.body, result->tokens.hand, result->tokens.face};
      for (int p = 0; p < kParts && status.is_ok(); ++p) {
        PartState& part = parts_[p];
        if (!part.stream) continue;
        sink_part_ = &part;
        status = part.stream->push(tokens[p], &MotionSession::on_frames, this);
      }
      history_[motion_tokens_ % history_capacity_] = result->tokens.body;
      ++motion_tokens_;
    }
  }
  if (status.is_ok()) status = assemble_ready();
  if (!status.is_ok()) {
    running_ = false;
    return status;
  }
  result->frames_released = frames_made_ - before;
  return Status::success();
}

int MotionSession::take_frames(motion::SmplxFrame* out, int capacity) {
  if (out == nullptr || capacity <= 0) return 0;
  const int n = capacity < queued_ ? capacity : queued_;
  for (int i = 0; i < n; ++i) {
    out[i] = queue_[queue_head_];
    queue_head_ = (queue_head_ + 1) % queue_capacity_;
  }
  queued_ -= n;
  return n;
}

}  // namespace t2mx::session
