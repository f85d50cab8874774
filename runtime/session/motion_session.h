// The streaming session: text in, SMPL-X frames out as they become final (docs/architecture.md,
// data flow). One step of the session is one step of the multi-indexing GPT: a token per
// modality, each pushed into its modality's streaming VQ decoder; a frame is assembled
// (motion_assembler.h: upper body from rotations, legs from positions) as soon as every
// modality of the model has released it, and waits in the session's frame queue until the app
// takes it.
//
// MotionModel: what every session of one model shares, read-only (the GPT, the decoders, the
// canonical skeleton). MotionSession: one conversation's state, in one arena (the caller's
// buffer or exactly one allocation); nothing is allocated after create() on any thread.
//
// continue_with(text) starts the next sentence from the current motion: a new condition, the
// last `history_tokens` body tokens fed back as the start of the new sequence, and the decoders'
// and root's state carried over, so the frames go on without a restart.
//
// Ownership: a session borrows its MotionModel (which must outlive it), the caller's buffer
// and thread pool. One thread uses a session at a time; any number of sessions may share a
// MotionModel across threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/arena/arena.h"
#include "runtime/core/result.h"
#include "runtime/gpt/gpt_model.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/gpt/token_generator.h"
#include "runtime/model/model.h"
#include "runtime/motion/humanml3d_stream.h"
#include "runtime/motion/motion_assembler.h"
#include "runtime/motion/skeleton.h"
#include "runtime/motion/smplx_sequence.h"
#include "runtime/vq/streaming_decoder.h"

namespace t2mx::session {

// The modalities a session decodes, in this order.
enum class Part { kBody = 0, kHand = 1, kFace = 2 };
constexpr int kParts = 3;

// How a MotionModel is prepared.
struct MotionModelOptions {
  // Who runs the VQ decoders' convolutions: t2mx's own int8 kernels (weights in place, shared)
  // or XNNPACK's f32 convolution (opt-in: an fp32 copy of the decoders' weights in the model,
  // and per-session operators, each with its own packed copy, in the session's arena;
  // runtime/vq/decoder_conv.h).
  vq::DecoderBackend decoder_backend = vq::DecoderBackend::kT2mx;
};

class MotionModel {
 public:
  // Prepares the GPT and every modality's decoder of a verified model. The canonical skeleton
  // is the model's (canonical_rest_joints) or, when the file records none, `skeleton`
  // (e.g. rig::Rig::rest_skeleton()); with neither, each session must be given one at
  // create(). Hand and face must be T2M-X layouts; the body is T2M-X or, for T2M-GPT files,
  // HumanML3D 263 at 20 fps, which the session maps to our body feature at 30 fps as it streams
  // (motion/humanml3d_stream.h; hands and face stay at rest). The model must outlive this object.
  static Result<std::unique_ptr<MotionModel>> prepare(const model::Model& model,
                                                      const motion::Skeleton* skeleton = nullptr,
                                                      const MotionModelOptions& options = {});

  vq::DecoderBackend decoder_backend() const { return decoder_backend_; }
  // Bytes prepared once for every session besides the file: the decoders' float copies (the
  // XNNPACK backend's fp32 weights among them). The GPT's are gpt().
  std::size_t decoder_prepared_bytes() const;

  const gpt::GptModel& gpt() const { return *gpt_; }
  // The decoder of `part`, or null when the model has no such modality.
  const vq::DecoderModel* decoder(Part part) const {
    return decoders_[static_cast<int>(part)] ? &*decoders_[static_cast<int>(part)] : nullptr;
  }
  // The canonical skeleton, when the file or prepare() gave one (else sessions bring theirs).
  bool has_skeleton() const { return has_skeleton_; }
  const motion::Skeleton& skeleton() const { return skeleton_; }
  int fps() const { return fps_; }  // of the frames a session makes (30)
  // The decoders' frame rate (the file's: 30, or 20 for a HumanML3D body) and their frames per
  // token: a token is frames_per_token() / decoder_fps() seconds.
  int decoder_fps() const { return decoder_fps_; }
  int frames_per_token() const { return frames_per_token_; }
  bool humanml3d_body() const { return humanml3d_body_; }
  int max_tokens() const { return gpt_->max_tokens(); }
  // The largest look-ahead (frames) of the model's decoders.
  int max_lookahead_frames() const { return max_lookahead_; }

 private:
  MotionModel() = default;
  std::unique_ptr<gpt::GptModel> gpt_;
  std::optional<vq::DecoderModel> decoders_[kParts];
  motion::Skeleton skeleton_{};
  bool has_skeleton_ = false;
  int fps_ = 30, decoder_fps_ = 30, frames_per_token_ = 4, max_lookahead_ = 0;
  bool humanml3d_body_ = false;
  vq::DecoderBackend decoder_backend_ = vq::DecoderBackend::kT2mx;
};

struct SessionOptions {
  gpt::SamplingOptions sampling;  // max_tokens 0: the model's longest motion
  std::uint64_t seed = 0;
  // > 0: the motion's target length; it sets sampling.max_tokens (rounded up to whole tokens)
  // and, unless sampling.min_tokens is larger, min_tokens to 3/4 of it, so END is not drawn
  // long before. Capped by the model's longest motion.
  float target_seconds = 0.0f;
  // Body tokens of the current motion that continue_with() feeds back (at most this many,
  // the most recent; capped so the next sentence keeps at least one token of room).
  int history_tokens = 8;
  // continue_with() after the motion ended: the first this-many frames of the next sentence
  // ease (smoothstep) from the old motion carried on at its last velocity, damped, into the
  // new one (the decoders flushed the old motion's tail as if nothing followed, so the new
  // frames would otherwise jump). 0..60; 0: no easing.
  int seam_blend_frames = 10;
  // When a motion ends, its last this-many frames come to rest (runtime/motion/end_settle.h)
  // instead of ending on the decoders' tail, whose last frame jumps: at most the frames its last
  // step releases (frames already released never change). 0..60; 0: the frames as decoded.
  int end_settle_frames = 3;
  motion::AssemblerOptions assembler;
};

// kInvalidArgument naming the option (the sampler's checks, a negative or non-finite
// target_seconds, history_tokens < 0).
Status validate_session_options(const SessionOptions& options);

// What a step did.
struct StepResult {
  gpt::StepTokens tokens;     // the tokens of this step (body END when the motion ended)
  int frames_released = 0;    // frames added to the queue by this step
  bool motion_ended = false;  // the body ended: every frame of the motion is in the queue
};

class MotionSession {
 public:
  // Bytes of the buffer a session needs, and its alignment.
  static std::size_t required_bytes(const MotionModel& model);
  static constexpr std::size_t kAlignment = 64;

  // In the caller's buffer (at least required_bytes, aligned to kAlignment), or with exactly
  // one allocation. `pool` may be null. `skeleton` (copied) is the canonical skeleton when the
  // model has none (MotionModel::has_skeleton()); neither: kFailedPrecondition.
  static Result<MotionSession> create(const MotionModel& model, void* buffer, std::size_t bytes,
                                      platform::ThreadPool* pool,
                                      const motion::Skeleton* skeleton = nullptr);
  static Result<MotionSession> create(const MotionModel& model, platform::ThreadPool* pool,
                                      const motion::Skeleton* skeleton = nullptr);

  MotionSession(MotionSession&&) noexcept;
  MotionSession& operator=(MotionSession&&) noexcept;
  MotionSession(const MotionSession&) = delete;
  MotionSession& operator=(const MotionSession&) = delete;
  ~MotionSession();

  // Starts a new motion from `text` at the origin (decoders, root and queue reset).
  // Errors: the options' (validate_session_options), kInvalidArgument for text with nothing
  // to tokenize.
  Status begin(std::string_view text, const SessionOptions& options,
               gpt::TextEncoding* info = nullptr);

  // The next sentence, continuing the current motion (which must have begun; it may have
  // ended). Frames still queued stay queued. Errors as begin(); kFailedPrecondition before
  // begin() or after cancel().
  Status continue_with(std::string_view text, const SessionOptions& options,
                       gpt::TextEncoding* info = nullptr);

  // One GPT step; its tokens go through the decoders and the frames that are now final join
  // the queue. kFailedPrecondition when no motion is running (before begin, after the end or
  // a cancel) or when the queue lacks room for what a step can release (take frames first:
  // queue_free() < step_release_bound()).
  Status step(StepResult* result);

  // Moves up to `capacity` queued frames into `out` (oldest first); returns how many.
  int take_frames(motion::SmplxFrame* out, int capacity);
  int frames_queued() const { return queued_; }
  int queue_capacity() const { return queue_capacity_; }
  int queue_free() const { return queue_capacity_ - queued_; }
  // The most frames one step can add (a token's frames, or at the end every frame the
  // decoders still hold).
  int step_release_bound() const;

  // Stops the motion now: no more frames are made (the decoders' unreleased frames are
  // dropped); frames already queued stay to be taken. Then step() and continue_with() refuse
  // until begin().
  void cancel();
  // Back to the state after create(): nothing running, queue empty.
  void reset();

  bool running() const { return running_; }
  int tokens() const { return motion_tokens_; }         // body tokens of the whole motion
  int frames_released() const { return frames_made_; }  // frames assembled since begin()
  std::size_t arena_bytes() const { return arena_.capacity(); }

 private:
  struct PartState {
    const vq::DecoderModel* decoder = nullptr;
    std::optional<vq::StreamingDecoder> stream;
    // A HumanML3D body: the decoder's 263-dim rows become 260-dim rows at 30 fps here.
    std::optional<motion::Humanml3dBodyStream> humanml3d;
    float* ring = nullptr;   // ring_frames x row_dim raw features, the assembler's input
    int feature_dim = 0;     // of the decoder's rows
    int row_dim = 0;         // of the ring's rows
    long long released = 0;  // rows in the ring since begin() (the assembler's frame index)
    long long skip = 0;      // decoder rows still to drop (a re-decoded history)
  };
  MotionSession() = default;
  static Result<MotionSession> bind(const MotionModel& model, arena::Arena arena,
                                    platform::ThreadPool* pool, const motion::Skeleton* skeleton);
  Status start(std::string_view text, const SessionOptions& options, gpt::TextEncoding* info,
               bool continuing);
  static void on_frames(void* context, const float* frames, int count);
  static void on_body_row(void* context, const float* row);
  void store_row(PartState* part, const float* row);
  Status assemble_ready();
  Status end_motion(int* released);

  const MotionModel* model_ = nullptr;
  arena::Arena arena_;
  std::optional<gpt::GptSession> gpt_;
  std::optional<gpt::TokenGenerator> generator_;
  std::optional<motion::MotionAssembler> assembler_;
  PartState parts_[kParts];
  PartState* sink_part_ = nullptr;  // the part on_frames() writes to
  int ring_frames_ = 0;
  long long assembled_ = 0;  // frames assembled since begin() (== frames_made_)
  motion::SmplxFrame* queue_ = nullptr;
  int queue_capacity_ = 0, queue_head_ = 0, queued_ = 0;
  int* history_ = nullptr;  // the motion's body tokens, a ring of history_capacity_
  int history_capacity_ = 0;
  int motion_tokens_ = 0, frames_made_ = 0;
  bool running_ = false, begun_ = false;
  Status sink_status_;
  // The seam of a continuation after the end (SessionOptions::seam_blend_frames).
  motion::SmplxFrame last_frame_{}, before_last_frame_{};  // the last two frames assembled
  motion::SmplxFrame seam_frame_{}, seam_previous_{};      // where the next sentence eases from
  int blend_total_ = 0, blend_done_ = 0;
  // The end of the motion (SessionOptions::end_settle_frames): the settle_length_ frames from
  // settle_from_ on.
  int end_settle_frames_ = 0;
  long long settle_from_ = -1;
  int settle_length_ = 0;
};

}  // namespace t2mx::session
