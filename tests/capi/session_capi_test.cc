// The session C API (runtime/include/t2mx/t2mx.h) on the tiny example model and the stand-in
// rig: it gives the frames the C++ session gives, by pull or callback, in a caller's buffer or
// one allocation; nothing is allocated after create on any thread; four threads sharing one
// model give what serial runs give; every misuse is a status and closes nothing. The opt-in
// XNNPACK decoder backend: its memory is in the plan, nothing allocates after create, and its
// frames are the same motion within the int8 activations' rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "runtime/include/t2mx/t2mx.h"
#include "runtime/rig/rig.h"
#include "runtime/session/motion_session.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/support/allocation_counter.h"

namespace {

constexpr const char* kSentence = "a person walks forward and waves the right hand";
constexpr const char* kNextSentence = "then the person sits down and smiles";

// The tiny example model's bytes, 64-byte aligned, for t2mx_model_open_bytes.
struct ModelBytes {
  ModelBytes() {
    const std::vector<std::uint8_t> bytes = t2mx::gpt::testing::example_bytes("tiny", 1);
    size = bytes.size();
    data = static_cast<std::uint8_t*>(std::aligned_alloc(64, (size + 63) / 64 * 64));
    std::memcpy(data, bytes.data(), size);
  }
  ~ModelBytes() { std::free(data); }
  std::uint8_t* data = nullptr;
  std::size_t size = 0;
};

t2mx_generation_options options(std::uint64_t seed) {
  t2mx_generation_options o;
  t2mx_generation_options_init(&o);
  o.seed = seed;
  o.min_tokens = 6;
  o.max_tokens = 14;
  return o;
}

class SessionCapi : public ::testing::Test {
 protected:
  void SetUp() override {
    t2mx_error error;
    ASSERT_EQ(t2mx_model_open_bytes(bytes_.data, bytes_.size, &model_, &error), T2MX_OK)
        << error.message;
    ASSERT_EQ(t2mx_rig_open(T2MX_STANDIN_RIG, &rig_, &error), T2MX_OK) << error.message;
    config_.rig = rig_;
  }
  void TearDown() override {
    t2mx_error error;
    EXPECT_EQ(t2mx_rig_close(rig_, &error), T2MX_OK) << error.message;
    EXPECT_EQ(t2mx_model_close(model_, &error), T2MX_OK) << error.message;
  }

  t2mx_session* create(const t2mx_session_config& config) {
    t2mx_session* session = nullptr;
    t2mx_error error;
    EXPECT_EQ(t2mx_session_create(model_, &config, nullptr, 0, &session, &error), T2MX_OK)
        << error.message;
    return session;
  }

  ModelBytes bytes_;
  t2mx_model* model_ = nullptr;
  t2mx_rig* rig_ = nullptr;
  t2mx_session_config config_{};
};

// Steps to the end, taking frames after every step (into a buffer sized before the first step,
// so the loop itself allocates nothing while `frames` has room).
void run_to_end(t2mx_session* session, std::vector<t2mx_frame>* frames) {
  const std::size_t start = frames->size();
  frames->resize(start + 4096);
  std::size_t taken = start;
  for (int guard = 0; guard < 1000; ++guard) {
    t2mx_step_info info;
    t2mx_error error;
    ASSERT_EQ(t2mx_session_step(session, &info, &error), T2MX_OK) << error.message;
    taken += t2mx_session_take_frames(session, frames->data() + taken,
                                      static_cast<std::uint32_t>(frames->size() - taken));
    if (info.motion_ended) break;
  }
  frames->resize(taken);
}

std::vector<t2mx_frame> generate(t2mx_session* session, std::uint64_t seed) {
  std::vector<t2mx_frame> frames;
  const t2mx_generation_options o = options(seed);
  t2mx_error error;
  EXPECT_EQ(t2mx_session_begin(session, kSentence, &o, &error), T2MX_OK) << error.message;
  run_to_end(session, &frames);
  return frames;
}

bool same_frames(const std::vector<t2mx_frame>& a, const std::vector<t2mx_frame>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof a[0]) == 0;
}

TEST_F(SessionCapi, GivesTheFramesOfTheCppSession) {
  t2mx_session* session = create(config_);
  ASSERT_NE(session, nullptr);
  const std::vector<t2mx_frame> frames = generate(session, 5);
  t2mx_session_destroy(session);
  ASSERT_GE(frames.size(), 6u * 4);

  t2mx::gpt::testing::LoadedModel loaded(t2mx::gpt::testing::example_bytes("tiny", 1));
  auto rig = t2mx::rig::Rig::open(T2MX_STANDIN_RIG);
  ASSERT_TRUE(rig.ok());
  const t2mx::motion::Skeleton skeleton = rig->rest_skeleton();
  auto motion = t2mx::session::MotionModel::prepare(loaded.model(), &skeleton);
  ASSERT_TRUE(motion.ok()) << motion.status().message();
  auto cpp = t2mx::session::MotionSession::create(*motion.value(), nullptr);
  ASSERT_TRUE(cpp.ok());
  t2mx::session::SessionOptions o;
  o.seed = 5;
  o.sampling.min_tokens = 6;
  o.sampling.max_tokens = 14;
  ASSERT_TRUE(cpp->begin(kSentence, o).is_ok());
  std::vector<t2mx::motion::SmplxFrame> expected;
  t2mx::session::StepResult step;
  do {
    ASSERT_TRUE(cpp->step(&step).is_ok());
    t2mx::motion::SmplxFrame f[64];
    for (int n; (n = cpp->take_frames(f, 64)) > 0;) expected.insert(expected.end(), f, f + n);
  } while (!step.motion_ended);
  ASSERT_EQ(expected.size(), frames.size());
  EXPECT_EQ(std::memcmp(expected.data(), frames.data(), frames.size() * sizeof frames[0]), 0);
}

struct Collected {
  std::vector<t2mx_frame> frames;
  int calls = 0;
};
void collect(void* user_data, const t2mx_frame* frames, std::uint32_t count) {
  auto* c = static_cast<Collected*>(user_data);
  c->frames.insert(c->frames.end(), frames, frames + count);
  ++c->calls;
}

TEST_F(SessionCapi, ACallbackGetsEveryFrameInOrder) {
  t2mx_session* pulled = create(config_);
  const std::vector<t2mx_frame> expected = generate(pulled, 9);
  t2mx_session_destroy(pulled);

  Collected collected;
  collected.frames.reserve(4096);
  t2mx_session_config config = config_;
  config.on_frames = collect;
  config.user_data = &collected;
  t2mx_session* session = create(config);
  const std::vector<t2mx_frame> left = generate(session, 9);
  t2mx_session_destroy(session);
  EXPECT_TRUE(left.empty());  // nothing stays queued: the callback took it all
  EXPECT_GT(collected.calls, 1);
  EXPECT_TRUE(same_frames(collected.frames, expected));
}

TEST_F(SessionCapi, ACallersBufferGivesWhatOneAllocationGives) {
  const std::size_t bytes = t2mx_session_required_bytes(model_, &config_);
  ASSERT_GT(bytes, 0u);
  void* buffer = std::aligned_alloc(T2MX_SESSION_ALIGNMENT, bytes + T2MX_SESSION_ALIGNMENT);
  t2mx_session* session = nullptr;
  t2mx_error error;
  EXPECT_EQ(t2mx_session_create(model_, &config_, buffer, bytes - 1, &session, &error),
            T2MX_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(error.message, "buffer"), nullptr) << error.message;
  EXPECT_EQ(session, nullptr);
  EXPECT_EQ(t2mx_session_create(model_, &config_, static_cast<char*>(buffer) + 16, bytes, &session,
                                &error),
            T2MX_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(error.message, "aligned"), nullptr) << error.message;
  ASSERT_EQ(t2mx_session_create(model_, &config_, buffer, bytes, &session, &error), T2MX_OK)
      << error.message;
  const std::vector<t2mx_frame> in_buffer = generate(session, 2);
  t2mx_session_destroy(session);
  std::free(buffer);

  session = create(config_);
  EXPECT_TRUE(same_frames(in_buffer, generate(session, 2)));
  t2mx_session_destroy(session);
}

TEST_F(SessionCapi, CreateAllocatesNothingInACallersBufferAndOnceWithout) {
  t2mx_session_config config = config_;
  config.skin_vertices = 1;
  const std::size_t bytes = t2mx_session_required_bytes(model_, &config);
  void* buffer = std::aligned_alloc(T2MX_SESSION_ALIGNMENT, bytes);
  t2mx_session* in_buffer = nullptr;
  t2mx_session* own = nullptr;
  t2mx_status_code a = T2MX_INTERNAL, b = T2MX_INTERNAL;
  std::size_t buffer_allocations = 0, own_allocations = 0, own_bytes = 0;
  {
    t2mx::test_support::AllocationCounter counter(t2mx::test_support::CountScope::kAllThreads);
    a = t2mx_session_create(model_, &config, buffer, bytes, &in_buffer, nullptr);
    buffer_allocations = counter.allocations();
  }
  {
    t2mx::test_support::AllocationCounter counter(t2mx::test_support::CountScope::kAllThreads);
    b = t2mx_session_create(model_, &config, nullptr, 0, &own, nullptr);
    own_allocations = counter.allocations();
    own_bytes = counter.bytes();
  }
  EXPECT_EQ(a, T2MX_OK);
  EXPECT_EQ(b, T2MX_OK);
  EXPECT_EQ(buffer_allocations, 0u);
  EXPECT_EQ(own_allocations, 1u);
  EXPECT_EQ(own_bytes, bytes);
  t2mx_session_destroy(in_buffer);
  t2mx_session_destroy(own);
  std::free(buffer);
}

TEST_F(SessionCapi, NothingIsAllocatedAfterCreateOnAnyThread) {
  t2mx_thread_pool* pool = nullptr;
  t2mx_error error;
  ASSERT_EQ(t2mx_thread_pool_create(2, &pool, &error), T2MX_OK);
  t2mx_session_config config = config_;
  config.pool = pool;
  config.skin_vertices = 1;
  t2mx_session* session = create(config);
  ASSERT_NE(session, nullptr);
  std::vector<t2mx_frame> frames(4096);
  std::vector<float> vertices(t2mx_session_vertex_floats(session));
  ASSERT_EQ(vertices.size(), std::size_t{t2mx_rig_num_vertices(rig_)} * 3);
  t2mx_generation_options o = options(4);
  std::size_t taken = 0;
  t2mx_joints joints;
  t2mx_status_code posed = T2MX_INTERNAL, continued = T2MX_INTERNAL;
  {
    t2mx::test_support::AllocationCounter counter(t2mx::test_support::CountScope::kAllThreads);
    t2mx_status_code begun = t2mx_session_begin(session, kSentence, &o, &error);
    for (int s = 0; s < 40 && begun == T2MX_OK; ++s) {
      if (s == 5) continued = t2mx_session_continue(session, kNextSentence, &o, &error);
      t2mx_step_info info;
      if (t2mx_session_step(session, &info, &error) != T2MX_OK) break;
      taken += t2mx_session_take_frames(session, frames.data() + taken, 64);
      if (info.motion_ended) break;
    }
    if (taken > 0) {
      posed =
          t2mx_session_pose(session, &frames[0], &joints, vertices.data(), vertices.size(), &error);
    }
    t2mx_session_cancel(session, nullptr);
    t2mx_session_reset(session, nullptr);
    EXPECT_EQ(counter.allocations(), 0u) << counter.bytes() << " bytes";
    EXPECT_EQ(begun, T2MX_OK);
  }
  EXPECT_EQ(continued, T2MX_OK);
  EXPECT_EQ(posed, T2MX_OK) << error.message;
  EXPECT_GT(taken, 0u);
  for (float v : vertices) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(t2mx_thread_pool_destroy(pool, &error), T2MX_FAILED_PRECONDITION);
  t2mx_session_destroy(session);
  EXPECT_EQ(t2mx_thread_pool_destroy(pool, &error), T2MX_OK);
}

TEST_F(SessionCapi, FourThreadsSharingAModelGiveWhatSerialRunsGive) {
  std::vector<t2mx_frame> serial[4], parallel[4];
  for (int t = 0; t < 4; ++t) {
    t2mx_session* session = create(config_);
    serial[t] = generate(session, 100 + t);
    t2mx_session_destroy(session);
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      t2mx_session* session = nullptr;
      if (t2mx_session_create(model_, &config_, nullptr, 0, &session, nullptr) != T2MX_OK) return;
      parallel[t] = generate(session, 100 + t);
      t2mx_session_destroy(session);
    });
  }
  for (auto& thread : threads) thread.join();
  for (int t = 0; t < 4; ++t) EXPECT_TRUE(same_frames(serial[t], parallel[t])) << "thread " << t;
}

TEST_F(SessionCapi, OptionsOutOfRangeAreRefusedByName) {
  t2mx_session* session = create(config_);
  struct Case {
    const char* name;
    void (*set)(t2mx_generation_options*);
  };
  const Case cases[] = {
      {"temperature", [](t2mx_generation_options* o) { o->temperature = -1.0f; }},
      {"temperature", [](t2mx_generation_options* o) { o->temperature = NAN; }},
      {"top_p", [](t2mx_generation_options* o) { o->top_p = 1.5f; }},
      {"top_k", [](t2mx_generation_options* o) { o->top_k = 0x80000000u; }},
      {"max_tokens", [](t2mx_generation_options* o) { o->max_tokens = 2; }},
      {"history_tokens", [](t2mx_generation_options* o) { o->history_tokens = 1000; }},
      {"target_seconds", [](t2mx_generation_options* o) { o->target_seconds = -2.0f; }},
      {"seam_blend_frames", [](t2mx_generation_options* o) { o->seam_blend_frames = 61; }},
      {"end_settle_frames", [](t2mx_generation_options* o) { o->end_settle_frames = 61; }},
  };
  for (const Case& c : cases) {
    t2mx_generation_options o = options(1);
    c.set(&o);
    t2mx_error error;
    EXPECT_EQ(t2mx_session_begin(session, kSentence, &o, &error), T2MX_INVALID_ARGUMENT) << c.name;
    EXPECT_NE(std::strstr(error.message, c.name), nullptr) << error.message;
    EXPECT_FALSE(t2mx_session_running(session));
  }
  t2mx_session_destroy(session);
}

TEST_F(SessionCapi, UseOutOfOrderIsAStatus) {
  t2mx_session* session = create(config_);
  t2mx_error error;
  t2mx_step_info info;
  EXPECT_EQ(t2mx_session_step(session, &info, &error), T2MX_FAILED_PRECONDITION);
  EXPECT_EQ(t2mx_session_continue(session, kSentence, nullptr, &error), T2MX_FAILED_PRECONDITION);
  EXPECT_EQ(t2mx_session_begin(session, nullptr, nullptr, &error), T2MX_INVALID_ARGUMENT);
  EXPECT_EQ(t2mx_session_begin(session, "", nullptr, &error), T2MX_INVALID_ARGUMENT);
  EXPECT_EQ(t2mx_session_begin(nullptr, kSentence, nullptr, &error), T2MX_INVALID_ARGUMENT);

  // A full queue: step refuses until frames are taken, and nothing is lost. (The tiny model's
  // decoders look 21 tokens ahead, so the queue holds over 200 frames: a long motion fills it.)
  t2mx_generation_options o = options(3);
  o.min_tokens = o.max_tokens = 100;
  ASSERT_EQ(t2mx_session_begin(session, kSentence, &o, &error), T2MX_OK);
  t2mx_status_code code = T2MX_OK;
  for (int s = 0; s < 200 && code == T2MX_OK; ++s) code = t2mx_session_step(session, &info, &error);
  EXPECT_EQ(code, T2MX_FAILED_PRECONDITION);
  EXPECT_NE(std::strstr(error.message, "queue"), nullptr) << error.message;
  const std::uint32_t queued = t2mx_session_frames_queued(session);
  EXPECT_GT(queued, 0u);
  EXPECT_LE(queued, t2mx_session_queue_capacity(session));
  std::vector<t2mx_frame> frames(queued);
  EXPECT_EQ(t2mx_session_take_frames(session, frames.data(), queued), queued);
  EXPECT_EQ(t2mx_session_step(session, &info, &error), T2MX_OK) << error.message;

  // Cancel mid-stream: queued frames stay, steps and continue refuse until begin.
  ASSERT_EQ(t2mx_session_cancel(session, &error), T2MX_OK);
  EXPECT_FALSE(t2mx_session_running(session));
  EXPECT_EQ(t2mx_session_step(session, &info, &error), T2MX_FAILED_PRECONDITION);
  EXPECT_EQ(t2mx_session_continue(session, kSentence, nullptr, &error), T2MX_FAILED_PRECONDITION);
  ASSERT_EQ(t2mx_session_reset(session, &error), T2MX_OK);
  EXPECT_EQ(t2mx_session_frames_queued(session), 0u);
  EXPECT_EQ(t2mx_session_begin(session, kSentence, nullptr, &error), T2MX_OK) << error.message;
  t2mx_session_destroy(session);
  EXPECT_EQ(t2mx_session_cancel(nullptr, &error), T2MX_INVALID_ARGUMENT);
  EXPECT_EQ(t2mx_session_frames_queued(nullptr), 0u);
}

TEST_F(SessionCapi, TheRigIsNeededToPoseAndSkinAndSizesTheVertexBuffer) {
  t2mx_session_config no_rig{};
  t2mx_session* session = nullptr;
  t2mx_error error;
  // The tiny model records no canonical skeleton: without a rig there is nothing to assemble on.
  EXPECT_EQ(t2mx_session_create(model_, &no_rig, nullptr, 0, &session, &error),
            T2MX_FAILED_PRECONDITION);
  EXPECT_NE(std::strstr(error.message, "skeleton"), nullptr) << error.message;
  no_rig.skin_vertices = 1;
  EXPECT_EQ(t2mx_session_create(model_, &no_rig, nullptr, 0, &session, &error),
            T2MX_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(error.message, "rig"), nullptr) << error.message;

  t2mx_session_config skin = config_;
  skin.skin_vertices = 1;
  EXPECT_GT(t2mx_session_required_bytes(model_, &skin),
            t2mx_session_required_bytes(model_, &config_));
  session = create(skin);
  const std::vector<t2mx_frame> frames = generate(session, 1);
  ASSERT_FALSE(frames.empty());
  t2mx_joints joints;
  std::vector<float> vertices(t2mx_session_vertex_floats(session));
  EXPECT_EQ(
      t2mx_session_pose(session, &frames[0], &joints, vertices.data(), vertices.size() - 1, &error),
      T2MX_INVALID_ARGUMENT);
  EXPECT_NE(std::strstr(error.message, "vertices"), nullptr) << error.message;
  EXPECT_EQ(t2mx_session_pose(session, nullptr, &joints, nullptr, 0, &error),
            T2MX_INVALID_ARGUMENT);
  t2mx_frame bad = frames[0];
  bad.body_pose[3][1] = NAN;
  EXPECT_EQ(t2mx_session_pose(session, &bad, &joints, vertices.data(), vertices.size(), &error),
            T2MX_INVALID_ARGUMENT);
  ASSERT_EQ(
      t2mx_session_pose(session, &frames[0], &joints, vertices.data(), vertices.size(), &error),
      T2MX_OK)
      << error.message;
  // The joints of the skinned and the joints-only pass agree.
  t2mx_session_destroy(session);
  session = create(config_);
  EXPECT_EQ(t2mx_session_vertex_floats(session), 0u);
  t2mx_joints joints_only;
  ASSERT_EQ(t2mx_session_pose(session, &frames[0], &joints_only, nullptr, 0, &error), T2MX_OK);
  EXPECT_EQ(std::memcmp(&joints, &joints_only, sizeof joints), 0);
  t2mx_session_destroy(session);
}

TEST_F(SessionCapi, NothingClosesWhileASessionUsesIt) {
  t2mx_session* session = create(config_);
  t2mx_error error;
  EXPECT_EQ(t2mx_model_close(model_, &error), T2MX_FAILED_PRECONDITION);
  EXPECT_NE(std::strstr(error.message, "1 session"), nullptr) << error.message;
  EXPECT_EQ(t2mx_rig_close(rig_, &error), T2MX_FAILED_PRECONDITION);
  // Still usable: nothing was released.
  EXPECT_FALSE(generate(session, 1).empty());
  t2mx_session_destroy(session);
  t2mx_session_destroy(nullptr);
}

TEST_F(SessionCapi, TheXnnpackDecoderBackendIsPlannedAndHeapFreeAfterCreate) {
  t2mx_model_options model_options;
  t2mx_model_options_init(&model_options);
  EXPECT_EQ(model_options.decoder_backend, std::uint32_t{T2MX_DECODER_BACKEND_T2MX});
  model_options.decoder_backend = T2MX_DECODER_BACKEND_XNNPACK;
  t2mx_model* xnn_model = nullptr;
  t2mx_error error;
  ASSERT_EQ(t2mx_model_open_bytes_with_options(bytes_.data, bytes_.size, &model_options, &xnn_model,
                                               &error),
            T2MX_OK)
      << error.message;
  // The fp32 copy of the decoders, and per session the operators' packed copies.
  EXPECT_GT(t2mx_model_decoder_prepared_bytes(xnn_model),
            t2mx_model_decoder_prepared_bytes(model_));
  const std::size_t own_bytes = t2mx_session_required_bytes(model_, &config_);
  const std::size_t xnn_bytes = t2mx_session_required_bytes(xnn_model, &config_);
  EXPECT_GT(xnn_bytes, own_bytes);

  t2mx_thread_pool* pool = nullptr;
  ASSERT_EQ(t2mx_thread_pool_create(2, &pool, &error), T2MX_OK);
  t2mx_session_config config = config_;
  config.pool = pool;
  void* buffer = std::aligned_alloc(T2MX_SESSION_ALIGNMENT, xnn_bytes);
  t2mx_session* session = nullptr;
  t2mx_status_code created = T2MX_INTERNAL;
  std::size_t create_allocations = 0, run_allocations = 0;
  {
    t2mx::test_support::AllocationCounter counter(t2mx::test_support::CountScope::kAllThreads);
    created = t2mx_session_create(xnn_model, &config, buffer, xnn_bytes, &session, &error);
    create_allocations = counter.allocations();
  }
  ASSERT_EQ(created, T2MX_OK) << error.message;
  EXPECT_EQ(create_allocations, 0u) << "XNNPACK's operators live in the caller's buffer";
  std::vector<t2mx_frame> frames(4096);
  std::size_t taken = 0;
  const t2mx_generation_options o = options(4);
  {
    t2mx::test_support::AllocationCounter counter(t2mx::test_support::CountScope::kAllThreads);
    t2mx_status_code begun = t2mx_session_begin(session, kSentence, &o, &error);
    for (int s = 0; s < 60 && begun == T2MX_OK; ++s) {
      t2mx_step_info info;
      if (t2mx_session_step(session, &info, &error) != T2MX_OK) break;
      taken += t2mx_session_take_frames(session, frames.data() + taken, 64);
      if (info.motion_ended) break;
    }
    t2mx_session_reset(session, nullptr);
    run_allocations = counter.allocations();
    EXPECT_EQ(begun, T2MX_OK);
  }
  EXPECT_EQ(run_allocations, 0u);
  frames.resize(taken);

  // The same tokens through the int8 decoders: the same motion, within int8 rounding.
  t2mx_session* own = create(config_);
  const std::vector<t2mx_frame> reference = generate(own, 4);
  t2mx_session_destroy(own);
  ASSERT_EQ(frames.size(), reference.size());
  ASSERT_FALSE(frames.empty());
  double worst_translation = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      worst_translation = std::max(worst_translation, std::fabs(double(frames[f].translation[k]) -
                                                                reference[f].translation[k]));
    }
  }
  EXPECT_LT(worst_translation, 0.05) << "metres";
  EXPECT_FALSE(same_frames(frames, reference)) << "the XNNPACK decoders did not run";

  t2mx_session_destroy(session);
  std::free(buffer);
  EXPECT_EQ(t2mx_thread_pool_destroy(pool, &error), T2MX_OK);
  EXPECT_EQ(t2mx_model_close(xnn_model, &error), T2MX_OK);
}

TEST_F(SessionCapi, AnUnknownDecoderBackendIsRefused) {
  t2mx_model_options model_options;
  t2mx_model_options_init(&model_options);
  model_options.decoder_backend = 7;
  t2mx_model* model = reinterpret_cast<t2mx_model*>(&model_options);  // must be reset to NULL
  t2mx_error error;
  EXPECT_EQ(
      t2mx_model_open_bytes_with_options(bytes_.data, bytes_.size, &model_options, &model, &error),
      T2MX_INVALID_ARGUMENT);
  EXPECT_EQ(model, nullptr);
  EXPECT_NE(std::strstr(error.message, "decoder_backend"), nullptr) << error.message;
  EXPECT_EQ(t2mx_model_open_with_options("/nonexistent.t2mx", nullptr, &model, &error),
            T2MX_NOT_FOUND);
}

}  // namespace
