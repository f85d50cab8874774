/* t2mx.h: the C API of libt2mx, text to expressive whole-body motion on the device.
 *
 * Plain C (C99 and C++), no C++ types, and no exception ever crosses it. Every function that
 * can fail returns a t2mx_status_code and, when `error` is not NULL, fills it with the code and
 * a message naming the field or argument at fault.
 *
 * Ownership: a t2mx_model is created by t2mx_model_open / t2mx_model_open_bytes and must be
 * released with t2mx_model_close. Strings returned by getters belong to the model and stay
 * valid until it is closed. A model may be read from several threads at once, and any number
 * of sessions on any threads share it. Rigs and thread pools are shared the same way. A model,
 * rig or pool refuses to close (T2MX_FAILED_PRECONDITION, nothing released) while a session
 * uses it. A session is used by one thread at a time.
 *
 * Memory: a session lives in one block, the caller's buffer (t2mx_session_required_bytes) or
 * exactly one allocation; from t2mx_session_create to t2mx_session_destroy no call allocates,
 * on any thread.
 */
#ifndef T2MX_T2MX_H_
#define T2MX_T2MX_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The library's version, e.g. "0.1.0". Static storage. */
const char* t2mx_version(void);

/* The .t2mx schema version this library reads (files of the same major, any minor). */
uint32_t t2mx_schema_major(void);
uint32_t t2mx_schema_minor(void);

/* Mirrors t2mx::StatusCode (runtime/core/status.h); the tens digit says who is at fault. */
typedef enum t2mx_status_code {
  T2MX_OK = 0,
  /* The caller: a bad argument or a call out of order. */
  T2MX_INVALID_ARGUMENT = 10,
  T2MX_FAILED_PRECONDITION = 11,
  T2MX_OUT_OF_RANGE = 12,
  /* The system: files and the OS. */
  T2MX_NOT_FOUND = 20,
  T2MX_IO_ERROR = 21,
  /* Resources: memory and arenas. */
  T2MX_OUT_OF_MEMORY = 30,
  T2MX_ARENA_EXHAUSTED = 31,
  /* The content of a file (model, rig, dataset, motion). */
  T2MX_INVALID_FILE = 40,
  T2MX_UNSUPPORTED_VERSION = 41,
  /* A bug in t2mx itself. */
  T2MX_INTERNAL = 50
} t2mx_status_code;

/* Short stable name of a code ("invalid_file"); "unknown" for other values. Static storage. */
const char* t2mx_status_code_name(t2mx_status_code code);

#define T2MX_ERROR_MESSAGE_CAPACITY 256

/* Filled by failing calls: the code and a NUL-terminated message (possibly truncated). */
typedef struct t2mx_error {
  t2mx_status_code code;
  char message[T2MX_ERROR_MESSAGE_CAPACITY];
} t2mx_error;

/* A loaded, verified model (opaque). */
typedef struct t2mx_model t2mx_model;

/* Maps the file at `path` read-only and verifies it; on success *model is the new model and
 * the mapping lives until t2mx_model_close. On failure *model is set to NULL. Errors:
 * T2MX_INVALID_ARGUMENT (NULL arguments), T2MX_NOT_FOUND / T2MX_IO_ERROR, T2MX_INVALID_FILE
 * (message names the field), T2MX_UNSUPPORTED_VERSION, T2MX_OUT_OF_MEMORY. */
t2mx_status_code t2mx_model_open(const char* path, t2mx_model** model, t2mx_error* error);

/* Verifies `size` bytes at `data`, which the model BORROWS: they must stay valid and unchanged
 * until t2mx_model_close. `data` must be 64-byte aligned (weights are used in place);
 * otherwise T2MX_INVALID_ARGUMENT. Other errors as t2mx_model_open. */
t2mx_status_code t2mx_model_open_bytes(const void* data, size_t size, t2mx_model** model,
                                       t2mx_error* error);

/* Who runs the VQ decoders' convolutions of a model's sessions. */
typedef enum t2mx_decoder_backend {
  /* t2mx's own int8 kernels: weights used in place from the file, shared by every session. */
  T2MX_DECODER_BACKEND_T2MX = 0,
  /* XNNPACK's f32 convolution (opt-in). The model keeps an fp32 copy of the decoders' weights
   * (an int8 file's dequantized: 4x their bytes; t2mx_model_decoder_prepared_bytes), and every
   * session makes its own XNNPACK operators, each with XNNPACK's packed copy of its weights,
   * inside the session's block (t2mx_session_required_bytes counts them). Activations stay
   * fp32: the frames are the float decode of the dequantized weights, not the int8 path's. */
  T2MX_DECODER_BACKEND_XNNPACK = 1
} t2mx_decoder_backend;

/* How a model is opened. Initialise with t2mx_model_options_init, then set fields. */
typedef struct t2mx_model_options {
  /* A t2mx_decoder_backend (held as uint32_t: any value a caller stores is defined, and one
   * that names no backend is refused). Default T2MX_DECODER_BACKEND_T2MX. */
  uint32_t decoder_backend;
} t2mx_model_options;

/* The defaults. NULL is ignored. */
void t2mx_model_options_init(t2mx_model_options* options);

/* t2mx_model_open / t2mx_model_open_bytes with `options` (NULL: the defaults). An unknown
 * decoder backend: T2MX_INVALID_ARGUMENT. A backend that cannot run here (XNNPACK on a CPU it
 * does not support) opens the model, and session creation reports why. */
t2mx_status_code t2mx_model_open_with_options(const char* path, const t2mx_model_options* options,
                                              t2mx_model** model, t2mx_error* error);
t2mx_status_code t2mx_model_open_bytes_with_options(const void* data, size_t size,
                                                    const t2mx_model_options* options,
                                                    t2mx_model** model, t2mx_error* error);

/* Releases the model (and its mapping, if it owns one). NULL is allowed (T2MX_OK). While
 * sessions of the model exist: T2MX_FAILED_PRECONDITION and nothing is released. */
t2mx_status_code t2mx_model_close(t2mx_model* model, t2mx_error* error);

/* Output frames per second (30 for T2M-X models). 0 for a NULL model. */
uint32_t t2mx_model_fps(const t2mx_model* model);
/* Frames per motion token (4). 0 for a NULL model. */
uint32_t t2mx_model_downsampling(const t2mx_model* model);
/* Longest motion, in tokens. 0 for a NULL model. */
uint32_t t2mx_model_max_tokens(const t2mx_model* model);
/* Bytes the model prepared at open for its decoders besides the file (float repacks; with the
 * XNNPACK backend its fp32 weights), shared by every session. 0 for NULL or a model sessions
 * cannot run. */
uint64_t t2mx_model_decoder_prepared_bytes(const t2mx_model* model);

/* Modalities, in file order: their count, and for index < count their name ("body", "hand",
 * "face") and feature size (260, 180, 56). Out of range or NULL: NULL / 0. */
uint32_t t2mx_model_num_modalities(const t2mx_model* model);
const char* t2mx_model_modality_name(const t2mx_model* model, uint32_t index);
uint32_t t2mx_model_modality_feature_dim(const t2mx_model* model, uint32_t index);

/* GPT branches, in file order: their count, and for index < count their name and the name of
 * the modality they predict. Out of range or NULL: NULL. */
uint32_t t2mx_model_num_branches(const t2mx_model* model);
const char* t2mx_model_branch_name(const t2mx_model* model, uint32_t index);
const char* t2mx_model_branch_modality(const t2mx_model* model, uint32_t index);

/* ---- Rigs: the avatar (a .t2mxrig file, `t2mx-convert rig`) ---- */

typedef struct t2mx_rig t2mx_rig;

/* Maps and verifies the rig at `path`. On failure *rig is NULL. Errors as t2mx_model_open. */
t2mx_status_code t2mx_rig_open(const char* path, t2mx_rig** rig, t2mx_error* error);
/* Releases the rig. NULL is allowed. While sessions use it: T2MX_FAILED_PRECONDITION. */
t2mx_status_code t2mx_rig_close(t2mx_rig* rig, t2mx_error* error);
/* Vertices of the rig's mesh. 0 for NULL. */
uint32_t t2mx_rig_num_vertices(const t2mx_rig* rig);

/* ---- Thread pools ---- */

typedef struct t2mx_thread_pool t2mx_thread_pool;

/* A pool of `num_threads` threads (the calling thread is one of them; 0 or 1: no workers;
 * at most 256). This is how the app sets a session's thread count: sessions given the pool
 * run their products on it. Sessions stepping on several threads may share one pool; they
 * take turns on it (pthreadpool runs one parallel region at a time). */
t2mx_status_code t2mx_thread_pool_create(uint32_t num_threads, t2mx_thread_pool** pool,
                                         t2mx_error* error);
/* Stops the threads. NULL is allowed. While sessions use it: T2MX_FAILED_PRECONDITION. */
t2mx_status_code t2mx_thread_pool_destroy(t2mx_thread_pool* pool, t2mx_error* error);
/* The threads the pool runs on (1 when the OS refused to start workers). 0 for NULL. */
uint32_t t2mx_thread_pool_num_threads(const t2mx_thread_pool* pool);

/* ---- Sessions: text in, SMPL-X frames out as they become final ---- */

typedef struct t2mx_session t2mx_session;

/* Joints per frame (SMPL-X: global, 21 body, jaw, 2 eyes, 2 x 15 hand). */
#define T2MX_NUM_JOINTS 55
/* Expression coefficients a frame carries (T2M-X models fill the first 50). */
#define T2MX_MAX_EXPRESSION 100

/* One frame of SMPL-X parameters: axis-angle radians, parent-relative; metres; 30 fps (a
 * T2M-GPT file's 20 fps HumanML3D body is mapped to 30 fps, its hands and face at rest). */
typedef struct t2mx_frame {
  float global_orient[3];       /* joint 0, world frame (y up, z forward) */
  float translation[3];         /* SMPL-X transl */
  float body_pose[21][3];       /* joints 1..21 */
  float jaw_pose[3];            /* joint 22 */
  float left_eye_pose[3];       /* joint 23 */
  float right_eye_pose[3];      /* joint 24 */
  float left_hand_pose[15][3];  /* joints 25..39 */
  float right_hand_pose[15][3]; /* joints 40..54 */
  float expression[T2MX_MAX_EXPRESSION];
} t2mx_frame;

/* Called by t2mx_session_step with the frames the step made final, oldest first; they are
 * then no longer queued. `frames` is valid for the call only. */
typedef void (*t2mx_frame_callback)(void* user_data, const t2mx_frame* frames, uint32_t count);

/* How a session is made. Zero-initialised means: no rig, the calling thread, frames pulled. */
typedef struct t2mx_session_config {
  /* The avatar, or NULL. With a rig, t2mx_session_pose works and, when the model records no
   * canonical skeleton, the rig's rest skeleton is the one the motion is assembled on. */
  const t2mx_rig* rig;
  /* Non-zero: t2mx_session_pose also skins the mesh (needs a rig; the buffer grows by it). */
  int skin_vertices;
  /* Where the products run; NULL: the calling thread. */
  t2mx_thread_pool* pool;
  /* NULL: frames wait in the queue for t2mx_session_take_frames. */
  t2mx_frame_callback on_frames;
  void* user_data;
} t2mx_session_config;

/* What to generate. t2mx_generation_options_init sets the defaults (in brackets). */
typedef struct t2mx_generation_options {
  uint64_t seed;           /* [0] the sampler's seed: the same seed, the same motion */
  float temperature;       /* [1] > 0; 0: greedy (argmax) */
  uint32_t top_k;          /* [0] > 0: only the k likeliest tokens */
  float top_p;             /* [1] in (0, 1]: the smallest set reaching this probability */
  float target_seconds;    /* [0] > 0: the motion's length (END not drawn before 3/4 of it) */
  uint32_t min_tokens;     /* [1] END is not drawn before this many tokens (4 frames each) */
  uint32_t max_tokens;     /* [0] > 0: the motion ends after this many tokens (0: the model's) */
  uint32_t history_tokens; /* [8] tokens of the current motion t2mx_session_continue feeds back */
  /* [10] t2mx_session_continue after the motion ended: frames of the next sentence that ease
   * from the old motion into the new (0..60; 0: none) */
  uint32_t seam_blend_frames;
  /* [3] when the motion ends, its last frames ease into the motion coming to rest instead of
   * ending on the decoders' tail (0..60; 0: the frames as decoded); only frames the motion's
   * last step releases: a frame already released never changes */
  uint32_t end_settle_frames;
} t2mx_generation_options;

void t2mx_generation_options_init(t2mx_generation_options* options);

/* Bytes and alignment of the buffer t2mx_session_create needs for this model and config
 * (the handle, the arena, and the rig's workspace). 0 for a NULL model. */
size_t t2mx_session_required_bytes(const t2mx_model* model, const t2mx_session_config* config);
#define T2MX_SESSION_ALIGNMENT 64

/* Creates a session of `model` in `buffer` (`bytes` >= t2mx_session_required_bytes, aligned to
 * T2MX_SESSION_ALIGNMENT), or, when buffer is NULL, in exactly one allocation. `config` may be
 * NULL (all zero). Errors: T2MX_INVALID_ARGUMENT (NULL model or session, a buffer too small or
 * misaligned, skin_vertices without a rig), T2MX_FAILED_PRECONDITION (a model the session
 * cannot run, e.g. a feature layout it does not assemble, or no skeleton: the model records
 * none and no rig was given), T2MX_OUT_OF_MEMORY. */
t2mx_status_code t2mx_session_create(t2mx_model* model, const t2mx_session_config* config,
                                     void* buffer, size_t bytes, t2mx_session** session,
                                     t2mx_error* error);
/* Ends the session (frees its block when the library allocated it). NULL is allowed. */
void t2mx_session_destroy(t2mx_session* session);

/* Starts a new motion from `text` (UTF-8, NUL-terminated) at the origin; queued frames are
 * dropped. `options` NULL: the defaults. Errors: T2MX_INVALID_ARGUMENT naming the option out
 * of range, or text with nothing to say. */
t2mx_status_code t2mx_session_begin(t2mx_session* session, const char* text,
                                    const t2mx_generation_options* options, t2mx_error* error);
/* The next sentence, continuing the current motion with no restart: a new condition, the
 * recent tokens, the decoders' state carried over. Queued frames stay. Errors as begin;
 * T2MX_FAILED_PRECONDITION before begin or after cancel / reset. */
t2mx_status_code t2mx_session_continue(t2mx_session* session, const char* text,
                                       const t2mx_generation_options* options, t2mx_error* error);

/* What one step made. Tokens are -1 when the branch gave none (the motion ended). */
typedef struct t2mx_step_info {
  int32_t body_token, hand_token, face_token;
  uint32_t frames_released; /* frames this step made final */
  int motion_ended;         /* non-zero: every frame of the motion has been released */
} t2mx_step_info;

/* One GPT step (a token per body part, four frames of motion); the frames now final are
 * queued, or given to the config's callback. `info` may be NULL. Errors:
 * T2MX_FAILED_PRECONDITION when no motion runs (before begin, after its end, a cancel or a
 * reset) or when the queue lacks room for what a step can release (take frames first). */
t2mx_status_code t2mx_session_step(t2mx_session* session, t2mx_step_info* info, t2mx_error* error);

/* Moves up to `capacity` queued frames into `frames`, oldest first; returns how many. */
uint32_t t2mx_session_take_frames(t2mx_session* session, t2mx_frame* frames, uint32_t capacity);
/* Frames waiting, and the queue's capacity. 0 for NULL. */
uint32_t t2mx_session_frames_queued(const t2mx_session* session);
uint32_t t2mx_session_queue_capacity(const t2mx_session* session);
/* Non-zero while a motion runs (begun, not ended, cancelled or reset). */
int t2mx_session_running(const t2mx_session* session);

/* Stops the motion now: no more frames are made; queued ones can still be taken. Step and
 * continue then refuse until begin. NULL: T2MX_INVALID_ARGUMENT. */
t2mx_status_code t2mx_session_cancel(t2mx_session* session, t2mx_error* error);
/* Back to the state after create: nothing running, the queue empty. */
t2mx_status_code t2mx_session_reset(t2mx_session* session, t2mx_error* error);

/* World-frame joints of a posed frame: rotations 3x3 row-major and positions, metres. */
typedef struct t2mx_joints {
  float world_rotations[T2MX_NUM_JOINTS][9];
  float world_positions[T2MX_NUM_JOINTS][3];
} t2mx_joints;

/* Floats t2mx_session_pose writes to `vertices`: num_vertices x 3 when the session skins,
 * else 0. */
size_t t2mx_session_vertex_floats(const t2mx_session* session);
/* Poses `frame` on the session's rig (forward kinematics; with skin_vertices the mesh too,
 * into `vertices`, `vertex_capacity` floats). Errors: T2MX_FAILED_PRECONDITION without a rig,
 * T2MX_INVALID_ARGUMENT for NULL or non-finite input or too small a vertex buffer. */
t2mx_status_code t2mx_session_pose(t2mx_session* session, const t2mx_frame* frame,
                                   t2mx_joints* joints, float* vertices, size_t vertex_capacity,
                                   t2mx_error* error);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* T2MX_T2MX_H_ */
