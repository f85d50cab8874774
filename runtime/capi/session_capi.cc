// The session part of the C API: a MotionSession (runtime/session) and, with a rig, a
// RigDriver, in one block: [handle | session arena | rig workspace], each 64-byte aligned. The
// block is the caller's buffer or the one allocation create() makes; nothing after create()
// allocates.
#include <climits>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <optional>

#include "runtime/capi/capi_handles.h"
#include "runtime/motion/smplx_sequence.h"
#include "runtime/rig/rig_driver.h"

namespace {

using t2mx::StatusCode;
using t2mx::capi::report;
using t2mx::capi::report_error;
using t2mx::capi::report_ok;
using t2mx::motion::SmplxFrame;

// t2mx_frame is SmplxFrame field for field, so frames cross the API by memcpy.
#define T2MX_SAME_FIELD(field)                                                \
  static_assert(offsetof(t2mx_frame, field) == offsetof(SmplxFrame, field) && \
                    sizeof(t2mx_frame::field) == sizeof(SmplxFrame::field),   \
                "t2mx_frame." #field " differs from SmplxFrame")
T2MX_SAME_FIELD(global_orient);
T2MX_SAME_FIELD(translation);
T2MX_SAME_FIELD(body_pose);
T2MX_SAME_FIELD(jaw_pose);
T2MX_SAME_FIELD(left_eye_pose);
T2MX_SAME_FIELD(right_eye_pose);
T2MX_SAME_FIELD(left_hand_pose);
T2MX_SAME_FIELD(right_hand_pose);
T2MX_SAME_FIELD(expression);
#undef T2MX_SAME_FIELD
static_assert(sizeof(t2mx_frame) == sizeof(SmplxFrame));
static_assert(T2MX_NUM_JOINTS == t2mx::motion::kNumJoints);
static_assert(sizeof(t2mx_joints) == sizeof(t2mx::rig::RigJoints));
static_assert(T2MX_SESSION_ALIGNMENT == t2mx::session::MotionSession::kAlignment);

constexpr std::size_t align64(std::size_t n) {
  return (n + 63) / 64 * 64;
}

// Frames moved per take_frames / callback round (they pass through the handle).
constexpr int kFrameChunk = 8;

}  // namespace

struct t2mx_session {
  t2mx_model* model = nullptr;
  const t2mx_rig* rig = nullptr;
  t2mx_thread_pool* pool = nullptr;
  t2mx_frame_callback on_frames = nullptr;
  void* user_data = nullptr;
  void* owned_block = nullptr;  // the allocation create() made, or null for a caller's buffer
  std::optional<t2mx::session::MotionSession> session;
  std::optional<t2mx::rig::RigDriver> driver;
  SmplxFrame chunk[kFrameChunk];
  t2mx_frame out_chunk[kFrameChunk];
};

namespace {

struct BlockLayout {
  std::size_t handle = 0, arena = 0, rig = 0;
  std::size_t total() const { return handle + arena + rig; }
};

t2mx::rig::RigDriverOptions driver_options(const t2mx_session_config& config) {
  t2mx::rig::RigDriverOptions options;
  options.skin_vertices = config.skin_vertices != 0;
  return options;
}

BlockLayout layout_of(const t2mx_model& model, const t2mx_session_config& config) {
  BlockLayout l;
  l.handle = align64(sizeof(t2mx_session));
  l.arena = align64(t2mx::session::MotionSession::required_bytes(*model.motion));
  if (config.rig != nullptr) {
    l.rig = align64(t2mx::rig::RigDriver::workspace_bytes(config.rig->rig, driver_options(config)));
  }
  return l;
}

// Options of the C API → the session's, with the unsigned counts checked to fit an int.
t2mx_status_code to_session_options(const t2mx_generation_options* in,
                                    t2mx::session::SessionOptions* out, t2mx_error* error) {
  t2mx_generation_options defaults;
  t2mx_generation_options_init(&defaults);
  const t2mx_generation_options& o = in ? *in : defaults;
  const struct {
    const char* name;
    uint32_t value;
  } counts[] = {{"top_k", o.top_k},
                {"min_tokens", o.min_tokens},
                {"max_tokens", o.max_tokens},
                {"history_tokens", o.history_tokens},
                {"seam_blend_frames", o.seam_blend_frames},
                {"end_settle_frames", o.end_settle_frames}};
  for (const auto& c : counts) {
    if (c.value > static_cast<uint32_t>(INT_MAX)) {
      return report_error(error, StatusCode::kInvalidArgument, "%s = %u is out of range", c.name,
                          c.value);
    }
  }
  out->seed = o.seed;
  out->sampling.temperature = o.temperature;
  out->sampling.greedy = o.temperature == 0.0f;
  out->sampling.top_k = static_cast<int>(o.top_k);
  out->sampling.top_p = o.top_p;
  out->sampling.min_tokens = static_cast<int>(o.min_tokens);
  out->sampling.max_tokens = static_cast<int>(o.max_tokens);
  out->target_seconds = o.target_seconds;
  out->history_tokens = static_cast<int>(o.history_tokens);
  out->seam_blend_frames = static_cast<int>(o.seam_blend_frames);
  out->end_settle_frames = static_cast<int>(o.end_settle_frames);
  return report(t2mx::session::validate_session_options(*out), error);
}

// Hands every queued frame to the app's callback, a chunk at a time.
void deliver_frames(t2mx_session* s) {
  for (;;) {
    const int n = s->session->take_frames(s->chunk, kFrameChunk);
    if (n == 0) return;
    std::memcpy(static_cast<void*>(s->out_chunk), s->chunk,
                static_cast<std::size_t>(n) * sizeof(SmplxFrame));
    s->on_frames(s->user_data, s->out_chunk, static_cast<uint32_t>(n));
  }
}

t2mx_status_code start(t2mx_session* session, const char* text,
                       const t2mx_generation_options* options, bool continuing, t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  if (text == nullptr) return report_error(error, StatusCode::kInvalidArgument, "text: null");
  t2mx::session::SessionOptions o;
  const t2mx_status_code checked = to_session_options(options, &o, error);
  if (checked != T2MX_OK) return checked;
  return report(
      continuing ? session->session->continue_with(text, o) : session->session->begin(text, o),
      error);
}

}  // namespace

extern "C" {

void t2mx_generation_options_init(t2mx_generation_options* options) {
  if (options == nullptr) return;
  const t2mx::session::SessionOptions d;
  options->seed = d.seed;
  options->temperature = d.sampling.temperature;
  options->top_k = static_cast<uint32_t>(d.sampling.top_k);
  options->top_p = d.sampling.top_p;
  options->target_seconds = d.target_seconds;
  options->min_tokens = static_cast<uint32_t>(d.sampling.min_tokens);
  options->max_tokens = static_cast<uint32_t>(d.sampling.max_tokens);
  options->history_tokens = static_cast<uint32_t>(d.history_tokens);
  options->seam_blend_frames = static_cast<uint32_t>(d.seam_blend_frames);
  options->end_settle_frames = static_cast<uint32_t>(d.end_settle_frames);
}

size_t t2mx_session_required_bytes(const t2mx_model* model, const t2mx_session_config* config) {
  if (model == nullptr || model->motion == nullptr) return 0;
  const t2mx_session_config none{};
  return layout_of(*model, config ? *config : none).total();
}

t2mx_status_code t2mx_session_create(t2mx_model* model, const t2mx_session_config* config,
                                     void* buffer, size_t bytes, t2mx_session** session,
                                     t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  *session = nullptr;
  if (model == nullptr) return report_error(error, StatusCode::kInvalidArgument, "model: null");
  if (model->motion == nullptr) return report(model->motion_status, error);
  const t2mx_session_config none{};
  const t2mx_session_config& c = config ? *config : none;
  if (c.skin_vertices != 0 && c.rig == nullptr) {
    return report_error(error, StatusCode::kInvalidArgument,
                        "config.skin_vertices: skinning needs config.rig");
  }
  const BlockLayout l = layout_of(*model, c);
  void* owned = nullptr;
  if (buffer == nullptr) {
    owned = ::operator new (l.total(), std::align_val_t{T2MX_SESSION_ALIGNMENT}, std::nothrow);
    if (owned == nullptr) {
      return report_error(error, StatusCode::kOutOfMemory, "session: %zu bytes", l.total());
    }
    buffer = owned;
    bytes = l.total();
  } else if (bytes < l.total()) {
    return report_error(error, StatusCode::kInvalidArgument,
                        "buffer: %zu bytes, a session of this model and config needs %zu", bytes,
                        l.total());
  } else if (reinterpret_cast<std::uintptr_t>(buffer) % T2MX_SESSION_ALIGNMENT != 0) {
    return report_error(error, StatusCode::kInvalidArgument,
                        "buffer: not aligned to %d bytes (T2MX_SESSION_ALIGNMENT)",
                        T2MX_SESSION_ALIGNMENT);
  }
  const auto release = [&](const t2mx::Status& status, t2mx_session* handle) {
    if (handle != nullptr) handle->~t2mx_session();
    if (owned != nullptr) ::operator delete (owned, std::align_val_t{T2MX_SESSION_ALIGNMENT});
    return report(status, error);
  };

  auto* base = static_cast<std::uint8_t*>(buffer);
  auto* handle = new (base) t2mx_session();
  handle->model = model;
  handle->rig = c.rig;
  handle->pool = c.pool;
  handle->on_frames = c.on_frames;
  handle->user_data = c.user_data;
  handle->owned_block = owned;
  const t2mx::motion::Skeleton* skeleton = c.rig ? &c.rig->rest : nullptr;
  auto made = t2mx::session::MotionSession::create(*model->motion, base + l.handle, l.arena,
                                                   c.pool ? &c.pool->pool : nullptr, skeleton);
  if (!made.ok()) return release(made.status(), handle);
  handle->session.emplace(std::move(made).value());
  if (c.rig != nullptr) {
    auto driver = t2mx::rig::RigDriver::create(c.rig->rig, driver_options(c),
                                               base + l.handle + l.arena, l.rig);
    if (!driver.ok()) return release(driver.status(), handle);
    handle->driver.emplace(std::move(driver).value());
    c.rig->sessions.fetch_add(1);
  }
  model->sessions.fetch_add(1);
  if (c.pool != nullptr) c.pool->sessions.fetch_add(1);
  *session = handle;
  return report_ok(error);
}

void t2mx_session_destroy(t2mx_session* session) {
  if (session == nullptr) return;
  session->model->sessions.fetch_sub(1);
  if (session->rig != nullptr) session->rig->sessions.fetch_sub(1);
  if (session->pool != nullptr) session->pool->sessions.fetch_sub(1);
  void* owned = session->owned_block;
  session->~t2mx_session();
  if (owned != nullptr) ::operator delete (owned, std::align_val_t{T2MX_SESSION_ALIGNMENT});
}

t2mx_status_code t2mx_session_begin(t2mx_session* session, const char* text,
                                    const t2mx_generation_options* options, t2mx_error* error) {
  return start(session, text, options, false, error);
}

t2mx_status_code t2mx_session_continue(t2mx_session* session, const char* text,
                                       const t2mx_generation_options* options, t2mx_error* error) {
  return start(session, text, options, true, error);
}

t2mx_status_code t2mx_session_step(t2mx_session* session, t2mx_step_info* info, t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  t2mx::session::StepResult step;
  const t2mx::Status status = session->session->step(&step);
  if (!status.is_ok()) return report(status, error);
  if (info != nullptr) {
    info->body_token = step.tokens.body;
    info->hand_token = step.tokens.hand;
    info->face_token = step.tokens.face;
    info->frames_released = static_cast<uint32_t>(step.frames_released);
    info->motion_ended = step.motion_ended ? 1 : 0;
  }
  if (session->on_frames != nullptr) deliver_frames(session);
  return report_ok(error);
}

uint32_t t2mx_session_take_frames(t2mx_session* session, t2mx_frame* frames, uint32_t capacity) {
  if (session == nullptr || frames == nullptr) return 0;
  uint32_t taken = 0;
  while (taken < capacity) {
    const int want =
        static_cast<int>(capacity - taken < kFrameChunk ? capacity - taken : kFrameChunk);
    const int n = session->session->take_frames(session->chunk, want);
    if (n == 0) break;
    std::memcpy(static_cast<void*>(frames + taken), session->chunk,
                static_cast<std::size_t>(n) * sizeof(SmplxFrame));
    taken += static_cast<uint32_t>(n);
  }
  return taken;
}

uint32_t t2mx_session_frames_queued(const t2mx_session* session) {
  return session ? static_cast<uint32_t>(session->session->frames_queued()) : 0;
}
uint32_t t2mx_session_queue_capacity(const t2mx_session* session) {
  return session ? static_cast<uint32_t>(session->session->queue_capacity()) : 0;
}
int t2mx_session_running(const t2mx_session* session) {
  return session && session->session->running() ? 1 : 0;
}

t2mx_status_code t2mx_session_cancel(t2mx_session* session, t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  session->session->cancel();
  return report_ok(error);
}

t2mx_status_code t2mx_session_reset(t2mx_session* session, t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  session->session->reset();
  return report_ok(error);
}

size_t t2mx_session_vertex_floats(const t2mx_session* session) {
  if (session == nullptr || !session->driver) return 0;
  return t2mx::rig::RigDriver::vertex_floats(session->rig->rig, session->driver->options());
}

t2mx_status_code t2mx_session_pose(t2mx_session* session, const t2mx_frame* frame,
                                   t2mx_joints* joints, float* vertices, size_t vertex_capacity,
                                   t2mx_error* error) {
  if (session == nullptr) return report_error(error, StatusCode::kInvalidArgument, "session: null");
  if (!session->driver) {
    return report_error(error, StatusCode::kFailedPrecondition,
                        "pose: the session has no rig (config.rig)");
  }
  if (frame == nullptr || joints == nullptr) {
    return report_error(error, StatusCode::kInvalidArgument, "%s: null",
                        frame == nullptr ? "frame" : "joints");
  }
  SmplxFrame smplx;
  std::memcpy(static_cast<void*>(&smplx), frame, sizeof smplx);  // same layout
  float full_pose[t2mx::motion::kNumJoints][3];
  t2mx::motion::frame_to_full_pose(smplx, full_pose);
  t2mx::rig::RigFrame rig_frame;
  rig_frame.full_pose = &full_pose[0][0];
  rig_frame.expression = smplx.expression;
  rig_frame.num_expression = t2mx::motion::kMaxExpression;
  std::memcpy(rig_frame.translation, smplx.translation, sizeof rig_frame.translation);
  t2mx::rig::RigJoints posed;
  const t2mx::Status status = session->driver->pose(rig_frame, &posed, vertices, vertex_capacity);
  if (!status.is_ok()) return report(status, error);
  std::memcpy(joints, &posed, sizeof posed);
  return report_ok(error);
}

}  // extern "C"
