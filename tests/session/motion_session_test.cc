// The streaming session on the tiny example model: its frames are exactly the offline path's
// (whole-sequence reference decode of the same tokens, denormalised, assembled), a sentence
// continued while running is the decode of all its tokens, nothing is allocated after create()
// on any thread, sessions on 4 threads give what serial runs give, and bad use is a status.
#include "runtime/session/motion_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "platform/thread_pool.h"
#include "runtime/core/sha256.h"
#include "runtime/motion/end_settle.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/motion/resample.h"
#include "runtime/rig/rig.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::session {
namespace {

constexpr const char* kSentence = "a person walks forward and waves the right hand";
constexpr const char* kNextSentence = "then the person sits down and smiles";

const gpt::testing::LoadedModel& tiny() {
  static const gpt::testing::LoadedModel* model =
      new gpt::testing::LoadedModel(gpt::testing::example_bytes("tiny", 1));
  return *model;
}

motion::Skeleton standin_skeleton() {
  Result<rig::Rig> rig = rig::Rig::open(T2MX_STANDIN_RIG);
  EXPECT_TRUE(rig.ok()) << rig.status().message();
  return rig->rest_skeleton();
}

const MotionModel& motion_model() {
  static const MotionModel* model = [] {
    const motion::Skeleton skeleton = standin_skeleton();
    auto prepared = MotionModel::prepare(tiny().model(), &skeleton);
    EXPECT_TRUE(prepared.ok()) << prepared.status().message();
    return prepared.value().release();
  }();
  return *model;
}

SessionOptions options(std::uint64_t seed) {
  SessionOptions o;
  o.seed = seed;
  o.sampling.min_tokens = 6;
  o.sampling.max_tokens = 14;
  return o;
}

struct Generated {
  std::vector<int> tokens[kParts];
  std::vector<motion::SmplxFrame> frames;
};

// Steps until the motion ends, taking the queued frames after every step.
void run_to_end(MotionSession* session, Generated* out) {
  std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
  for (int guard = 0; guard < 10000; ++guard) {
    StepResult step;
    const Status status = session->step(&step);
    ASSERT_TRUE(status.is_ok()) << status.message();
    if (!step.motion_ended) {
      out->tokens[0].push_back(step.tokens.body);
      out->tokens[1].push_back(step.tokens.hand);
      out->tokens[2].push_back(step.tokens.face);
    }
    const int n = session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
    out->frames.insert(out->frames.end(), buffer.begin(), buffer.begin() + n);
    if (step.motion_ended) return;
  }
  FAIL() << "the motion never ended";
}

Generated generate(const MotionModel& model, std::uint64_t seed, platform::ThreadPool* pool) {
  Generated g;
  auto session = MotionSession::create(model, pool);
  EXPECT_TRUE(session.ok()) << session.status().message();
  EXPECT_TRUE(session->begin(kSentence, options(seed)).is_ok());
  run_to_end(&*session, &g);
  return g;
}

// The offline path: every part's tokens decoded whole by the reference, raw = f * std + mean,
// assembled frame by frame, the last frames settled (the session's default end_settle_frames).
std::vector<motion::SmplxFrame> offline_frames(const MotionModel& model,
                                               const std::vector<int> (&tokens)[kParts]) {
  std::vector<float> raw[kParts];
  int frames = 0;
  for (int p = 0; p < kParts; ++p) {
    const vq::DecoderModel* decoder = model.decoder(static_cast<Part>(p));
    if (decoder == nullptr) continue;
    auto decoded =
        vq::reference_decode(*decoder, tokens[p].data(), static_cast<int>(tokens[p].size()));
    EXPECT_TRUE(decoded.ok()) << decoded.status().message();
    raw[p] = std::move(decoded).value();
    const int dim = decoder->feature_dim();
    frames = static_cast<int>(raw[p].size()) / dim;
    for (std::size_t i = 0; i < raw[p].size(); ++i) {
      const int c = static_cast<int>(i % static_cast<std::size_t>(dim));
      raw[p][i] = raw[p][i] * decoder->stddev()[c] + decoder->mean()[c];
    }
  }
  std::vector<motion::SmplxFrame> out(static_cast<std::size_t>(frames));
  const auto data = [&](int p) { return raw[p].empty() ? nullptr : raw[p].data(); };
  EXPECT_TRUE(
      motion::assemble_sequence(model.skeleton(), {}, data(0), data(1), data(2), frames, out.data())
          .is_ok());
  motion::settle_motion_end(out.data(), frames, SessionOptions{}.end_settle_frames);
  return out;
}

void expect_same_frames(const std::vector<motion::SmplxFrame>& a,
                        const std::vector<motion::SmplxFrame>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t f = 0; f < a.size(); ++f) {
    ASSERT_EQ(std::memcmp(&a[f], &b[f], sizeof(motion::SmplxFrame)), 0) << "frame " << f;
  }
}

TEST(MotionSession, FramesAreTheOfflineDecodeOfTheSameTokensAssembled) {
  ASSERT_TRUE(tiny().ok()) << tiny().error();
  const MotionModel& model = motion_model();
  const Generated g = generate(model, 3, nullptr);
  ASSERT_GE(g.tokens[0].size(), 6u);
  EXPECT_EQ(g.frames.size(), g.tokens[0].size() * model.frames_per_token());
  expect_same_frames(g.frames, offline_frames(model, g.tokens));
  for (const motion::SmplxFrame& f : g.frames) {
    for (float v : f.translation) ASSERT_TRUE(std::isfinite(v));
  }
}

// The same frames, bit for bit, on every CPU path: x86-64 (native, @avx2, @reference) and
// aarch64 under QEMU (dot product, @cortex_a72, @reference) check this one hash (stronger than
// the 1e-5 m the avatar needs: the tokens, the decode and the assembly agree exactly).
TEST(MotionSession, TheFramesOfOneSeedAreTheSameOnEveryCpu) {
  const Generated g = generate(motion_model(), 3, nullptr);
  Sha256 hash;
  hash.update(g.frames.data(), g.frames.size() * sizeof(motion::SmplxFrame));
  char hex[65];
  hash.finish_hex(hex);
  EXPECT_STREQ(hex, "820f22e14aeae85b22e943c95828d8c228b6d500d516d4d5f9343f5871fdbf4e")
      << g.frames.size() << " frames";
}

TEST(MotionSession, ASentenceContinuedWhileRunningIsTheDecodeOfAllItsTokens) {
  const MotionModel& model = motion_model();
  auto session = MotionSession::create(model, nullptr);
  ASSERT_TRUE(session.ok()) << session.status().message();
  ASSERT_TRUE(session->begin(kSentence, options(5)).is_ok());
  Generated g;
  std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
  for (int i = 0; i < 4; ++i) {  // min_tokens is 6: the first sentence is still running
    StepResult step;
    ASSERT_TRUE(session->step(&step).is_ok());
    ASSERT_FALSE(step.motion_ended);
    for (int p = 0; p < kParts; ++p) {
      g.tokens[p].push_back(p == 0   ? step.tokens.body
                            : p == 1 ? step.tokens.hand
                                     : step.tokens.face);
    }
    const int n = session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
    g.frames.insert(g.frames.end(), buffer.begin(), buffer.begin() + n);
  }
  ASSERT_TRUE(session->continue_with(kNextSentence, options(6)).is_ok());
  run_to_end(&*session, &g);
  EXPECT_GT(g.tokens[0].size(), 4u + 5u);
  EXPECT_EQ(session->tokens(), static_cast<int>(g.tokens[0].size()));
  expect_same_frames(g.frames, offline_frames(model, g.tokens));
}

TEST(MotionSession, ASentenceContinuedAfterTheEndGoesOnFromWhereTheMotionStopped) {
  const MotionModel& model = motion_model();
  auto session = MotionSession::create(model, nullptr);
  ASSERT_TRUE(session.ok());
  ASSERT_TRUE(session->begin(kSentence, options(8)).is_ok());
  Generated first;
  run_to_end(&*session, &first);
  ASSERT_FALSE(session->running());
  ASSERT_TRUE(session->continue_with(kNextSentence, options(9)).is_ok());
  Generated second;
  run_to_end(&*session, &second);
  EXPECT_EQ(second.frames.size(), second.tokens[0].size() * model.frames_per_token());
  EXPECT_EQ(session->tokens(), static_cast<int>(first.tokens[0].size() + second.tokens[0].size()));
  // The root goes on from the last frame (a restart would put it back at the origin).
  const motion::SmplxFrame& last = first.frames.back();
  const motion::SmplxFrame& next = second.frames.front();
  const float step = std::hypot(next.translation[0] - last.translation[0],
                                next.translation[2] - last.translation[2]);
  const float from_origin = std::hypot(last.translation[0], last.translation[2]);
  EXPECT_LT(step, 0.5f) << "the continuation jumped " << step << " m";
  if (from_origin > 1.0f) {
    EXPECT_GT(std::hypot(next.translation[0], next.translation[2]), 0.5f);
  }
}

TEST(MotionSession, AContinuationAfterTheEndEasesOnlyItsFirstFrames) {
  const MotionModel& model = motion_model();
  Generated eased[2];
  for (int blend : {0, 10}) {
    auto session = MotionSession::create(model, nullptr);
    ASSERT_TRUE(session.ok());
    ASSERT_TRUE(session->begin(kSentence, options(8)).is_ok());
    Generated first;
    run_to_end(&*session, &first);
    SessionOptions next = options(9);
    next.seam_blend_frames = blend;
    ASSERT_TRUE(session->continue_with(kNextSentence, next).is_ok());
    run_to_end(&*session, &eased[blend == 0 ? 0 : 1]);
  }
  const std::vector<motion::SmplxFrame>& plain = eased[0].frames;
  const std::vector<motion::SmplxFrame>& blended = eased[1].frames;
  ASSERT_EQ(plain.size(), blended.size());
  ASSERT_GT(plain.size(), 10u);
  for (std::size_t f = 0; f < plain.size(); ++f) {
    const bool same = std::memcmp(&plain[f], &blended[f], sizeof plain[f]) == 0;
    EXPECT_EQ(same, f >= 10) << "frame " << f;
  }
  SessionOptions bad = options(1);
  bad.seam_blend_frames = 61;
  EXPECT_EQ(validate_session_options(bad).code(), StatusCode::kInvalidArgument);
}

TEST(MotionSession, AMotionsLastFramesComeToRestAndNoOthersChange) {
  const MotionModel& model = motion_model();
  std::vector<motion::SmplxFrame> frames[2];
  for (int settle : {0, 4}) {
    auto session = MotionSession::create(model, nullptr);
    ASSERT_TRUE(session.ok());
    SessionOptions o = options(3);
    o.end_settle_frames = settle;
    ASSERT_TRUE(session->begin(kSentence, o).is_ok());
    Generated g;
    run_to_end(&*session, &g);
    frames[settle == 0 ? 0 : 1] = g.frames;
  }
  const std::vector<motion::SmplxFrame>& decoded = frames[0];
  const std::vector<motion::SmplxFrame>& settled = frames[1];
  ASSERT_EQ(decoded.size(), settled.size());
  const std::size_t n = decoded.size();
  ASSERT_GT(n, 8u);
  for (std::size_t f = 0; f < n; ++f) {
    const bool same = std::memcmp(&decoded[f], &settled[f], sizeof decoded[f]) == 0;
    EXPECT_EQ(same, f < n - 4) << "frame " << f;
  }
  // The last frame is the one before carried on at 0.8 of its velocity, all of it.
  motion::SmplxFrame carried;
  motion::interpolate_frame(settled[n - 3], settled[n - 2], 1.8f, &carried);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(settled[n - 1].translation[i], carried.translation[i], 1e-6f);
    EXPECT_NEAR(settled[n - 1].translation[i] - settled[n - 2].translation[i],
                0.8f * (settled[n - 2].translation[i] - settled[n - 3].translation[i]), 1e-5f);
  }
  SessionOptions bad = options(1);
  bad.end_settle_frames = 61;
  EXPECT_EQ(validate_session_options(bad).code(), StatusCode::kInvalidArgument);
}

// The tiny model with causal decoders that look 8 frames ahead: frames are released all along a
// motion, and only the last few with its end.
const MotionModel& causal_motion_model() {
  static const MotionModel* model = [] {
    auto source = converter::make_example_float_model(converter::example_config("tiny"), 1);
    EXPECT_TRUE(source.ok()) << source.status().message();
    converter::FloatModel m = std::move(source).value();
    for (converter::FloatModality& modality : m.modalities) {
      modality.decoder.padding_mode = fb::PaddingMode::CAUSAL;
      modality.decoder.lookahead_frames = 1;  // the last frames wait for the end
    }
    auto built = converter::build_model_file(m, converter::WriteOptions{});
    EXPECT_TRUE(built.ok()) << built.status().message();
    static const gpt::testing::LoadedModel loaded(converter::serialize_model(*built->model));
    EXPECT_TRUE(loaded.ok()) << loaded.error();
    const motion::Skeleton skeleton = standin_skeleton();
    auto prepared = MotionModel::prepare(loaded.model(), &skeleton);
    EXPECT_TRUE(prepared.ok()) << prepared.status().message();
    return prepared.value().release();
  }();
  return *model;
}

// More settle frames than the last step releases: frames released before it never change (the
// app may have shown them), and the last step's frames come to rest over their own length (a
// ramp over 60 would start part-way up, itself a jump).
TEST(MotionSession, ALongEndSettleNeverChangesFramesReleasedBeforeTheLastStep) {
  const MotionModel& model = causal_motion_model();
  std::vector<motion::SmplxFrame> frames[2];
  int last_step_frames = 0;
  for (int settle : {0, 60}) {
    auto session = MotionSession::create(model, nullptr);
    ASSERT_TRUE(session.ok()) << session.status().message();
    SessionOptions o = options(3);
    o.end_settle_frames = settle;
    o.sampling.min_tokens = o.sampling.max_tokens = 24;  // long enough to release frames early
    std::vector<motion::SmplxFrame>& out = frames[settle == 0 ? 0 : 1];
    ASSERT_TRUE(session->begin(kSentence, o).is_ok());
    std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
    StepResult step;
    do {
      ASSERT_TRUE(session->step(&step).is_ok());
      const int n = session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
      out.insert(out.end(), buffer.begin(), buffer.begin() + n);
    } while (!step.motion_ended);
    last_step_frames = step.frames_released;
  }
  const std::vector<motion::SmplxFrame>& decoded = frames[0];
  const std::vector<motion::SmplxFrame>& settled = frames[1];
  ASSERT_EQ(decoded.size(), settled.size());
  const std::size_t n = decoded.size();
  ASSERT_GE(last_step_frames, 3) << n;
  ASSERT_LT(last_step_frames, 60) << n;  // so the settle is cut to the last step's frames
  const std::size_t first_settled = n - static_cast<std::size_t>(last_step_frames);
  ASSERT_GE(first_settled, 2u);
  for (std::size_t f = 0; f < n; ++f) {
    const bool same = std::memcmp(&decoded[f], &settled[f], sizeof decoded[f]) == 0;
    EXPECT_EQ(same, f < first_settled) << "frame " << f;
  }
  // The ramp runs over those frames alone: the decode settled over the last step's length.
  std::vector<motion::SmplxFrame> expected = decoded;
  motion::settle_motion_end(expected.data(), static_cast<int>(n), last_step_frames);
  expect_same_frames(settled, expected);
}

TEST(MotionSession, ACallersBufferGivesTheSameFramesAsOneAllocation) {
  const MotionModel& model = motion_model();
  const std::size_t bytes = MotionSession::required_bytes(model);
  void* buffer = std::aligned_alloc(MotionSession::kAlignment, (bytes + 63) / 64 * 64);
  Generated in_buffer;
  {
    auto session = MotionSession::create(model, buffer, bytes, nullptr);
    ASSERT_TRUE(session.ok()) << session.status().message();
    EXPECT_EQ(session->arena_bytes(), bytes);
    ASSERT_TRUE(session->begin(kSentence, options(3)).is_ok());
    run_to_end(&*session, &in_buffer);
  }
  std::free(buffer);
  expect_same_frames(in_buffer.frames, generate(model, 3, nullptr).frames);
}

TEST(MotionSession, NothingIsAllocatedAfterCreateOnAnyThread) {
  const MotionModel& model = motion_model();
  platform::ThreadPool pool(2);
  auto session = MotionSession::create(model, &pool);
  ASSERT_TRUE(session.ok());
  std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
  int frames = 0;
  bool ended = false;
  EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD({
    Status s = session->begin(kSentence, options(11));
    for (int i = 0; i < 3 && s.is_ok(); ++i) {
      StepResult step;
      s = session->step(&step);
      frames += session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
    }
    if (s.is_ok()) s = session->continue_with(kNextSentence, options(12));
    for (int i = 0; i < 100 && s.is_ok() && !ended; ++i) {
      StepResult step;
      s = session->step(&step);
      ended = step.motion_ended;
      frames += session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
    }
    EXPECT_TRUE(s.is_ok());
  });
  EXPECT_TRUE(ended);
  EXPECT_EQ(frames, session->tokens() * model.frames_per_token());
}

TEST(MotionSession, SessionsOnFourThreadsGiveWhatSerialRunsGive) {
  const MotionModel& model = motion_model();
  std::vector<Generated> serial, parallel(4);
  for (int t = 0; t < 4; ++t) serial.push_back(generate(model, 20 + t, nullptr));
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] { parallel[t] = generate(model, 20 + t, nullptr); });
  }
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(serial[t].tokens[0], parallel[t].tokens[0]);
    expect_same_frames(serial[t].frames, parallel[t].frames);
  }
}

TEST(MotionSession, ATargetDurationSetsTheMotionsLength) {
  const MotionModel& model = motion_model();
  auto session = MotionSession::create(model, nullptr);
  ASSERT_TRUE(session.ok());
  SessionOptions o = options(4);
  o.target_seconds = 1.0f;  // 30 frames = 7.5 tokens: at most 8, END not before 6
  o.sampling.min_tokens = 0;
  ASSERT_TRUE(session->begin(kSentence, o).is_ok());
  Generated g;
  run_to_end(&*session, &g);
  EXPECT_GE(g.tokens[0].size(), 6u);
  EXPECT_LE(g.tokens[0].size(), 8u);
}

TEST(MotionSession, BadUseIsAClearStatus) {
  const MotionModel& model = motion_model();
  StepResult step;
  char tiny_buffer[64];
  EXPECT_EQ(MotionSession::create(model, tiny_buffer, sizeof tiny_buffer, nullptr).status().code(),
            StatusCode::kInvalidArgument);
  auto session = MotionSession::create(model, nullptr);
  ASSERT_TRUE(session.ok());
  EXPECT_EQ(session->step(&step).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(session->continue_with(kSentence, options(1)).code(), StatusCode::kFailedPrecondition);
  const Status blank = session->begin("   ", options(1));
  EXPECT_EQ(blank.code(), StatusCode::kInvalidArgument) << blank.message();
  SessionOptions bad = options(1);
  bad.target_seconds = std::nanf("");
  EXPECT_EQ(session->begin(kSentence, bad).code(), StatusCode::kInvalidArgument);
  bad = options(1);
  bad.history_tokens = 65;
  EXPECT_EQ(session->begin(kSentence, bad).code(), StatusCode::kInvalidArgument);
  bad = options(1);
  bad.sampling.temperature = -1.0f;
  EXPECT_EQ(session->begin(kSentence, bad).code(), StatusCode::kInvalidArgument);

  // A full queue: step refuses until frames are taken.
  SessionOptions long_motion = options(2);
  long_motion.sampling.min_tokens = model.max_tokens();
  long_motion.sampling.max_tokens = 0;
  ASSERT_GT(model.max_tokens() * model.frames_per_token(), session->queue_capacity());
  ASSERT_TRUE(session->begin(kSentence, long_motion).is_ok());
  Status s;
  while ((s = session->step(&step)).is_ok() && !step.motion_ended) {
  }
  ASSERT_FALSE(step.motion_ended);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition) << s.message();
  EXPECT_LT(session->queue_free(), session->step_release_bound());
  motion::SmplxFrame frame;
  EXPECT_EQ(session->take_frames(&frame, 1), 1);
  while (session->take_frames(&frame, 1) == 1) {
  }
  EXPECT_TRUE(session->step(&step).is_ok());
  // Cancel: no more steps or continuation; queued frames can still be taken.
  ASSERT_TRUE(session->begin(kSentence, options(2)).is_ok());
  ASSERT_TRUE(session->step(&step).is_ok());
  session->cancel();
  EXPECT_EQ(session->step(&step).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(session->continue_with(kSentence, options(1)).code(), StatusCode::kFailedPrecondition);
  session->reset();
  EXPECT_EQ(session->frames_queued(), 0);
  EXPECT_EQ(session->step(&step).code(), StatusCode::kFailedPrecondition);
}

TEST(MotionSession, AModelWithoutASkeletonTakesOnePerSession) {
  ASSERT_TRUE(tiny().ok());
  auto prepared = MotionModel::prepare(tiny().model(), nullptr);
  ASSERT_TRUE(prepared.ok()) << prepared.status().message();
  EXPECT_FALSE(prepared.value()->has_skeleton());
  EXPECT_EQ(MotionSession::create(*prepared.value(), nullptr).status().code(),
            StatusCode::kFailedPrecondition);
  const motion::Skeleton skeleton = standin_skeleton();
  auto session = MotionSession::create(*prepared.value(), nullptr, &skeleton);
  ASSERT_TRUE(session.ok()) << session.status().message();
  Generated with_own_skeleton;
  ASSERT_TRUE(session->begin(kSentence, options(3)).is_ok());
  run_to_end(&*session, &with_own_skeleton);
  expect_same_frames(with_own_skeleton.frames, generate(motion_model(), 3, nullptr).frames);
}

// A T2M-GPT-shaped file: the tiny example with one body branch whose decoder gives HumanML3D
// 263 features at 20 fps (statistics of the right scale: metres, radians), no hand or face.
const gpt::testing::LoadedModel& humanml3d_tiny() {
  static const gpt::testing::LoadedModel* model = [] {
    auto source = converter::make_example_float_model(converter::example_config("tiny"), 4);
    EXPECT_TRUE(source.ok()) << source.status().message();
    converter::FloatModel m = std::move(source).value();
    m.fps = 20;
    m.modalities.resize(1);
    converter::FloatModality& body = m.modalities[0];
    body.feature_layout = fb::FeatureLayout::HUMANML3D_263;
    body.feature_dim = motion::kHumanMl3dDim;
    body.mean.assign(motion::kHumanMl3dDim, 0.0f);
    body.mean[3] = 0.9f;  // root height
    body.std.assign(motion::kHumanMl3dDim, 0.05f);
    converter::FloatConv1d& out = body.decoder.conv_out;
    out.out = motion::kHumanMl3dDim;
    out.weight.resize(static_cast<std::size_t>(out.out) * out.in * out.kernel, 0.01f);
    for (std::size_t i = 0; i < out.weight.size(); ++i) {
      out.weight[i] = 0.02f * static_cast<float>(static_cast<int>(i * 2654435761u % 17) - 8);
    }
    out.bias.assign(out.out, 0.0f);
    m.gpt.branches.resize(1);  // body
    auto built = converter::build_model_file(m, converter::WriteOptions{});
    EXPECT_TRUE(built.ok()) << built.status().message();
    return new gpt::testing::LoadedModel(converter::serialize_model(*built->model));
  }();
  return *model;
}

TEST(MotionSession, AHumanMl3dBodyStreamsWhatTheOfflineMappingGivesAt30Fps) {
  ASSERT_TRUE(humanml3d_tiny().ok()) << humanml3d_tiny().error();
  const motion::Skeleton skeleton = standin_skeleton();
  auto prepared = MotionModel::prepare(humanml3d_tiny().model(), &skeleton);
  ASSERT_TRUE(prepared.ok()) << prepared.status().message();
  const MotionModel& model = *prepared.value();
  EXPECT_TRUE(model.humanml3d_body());
  EXPECT_EQ(model.fps(), 30);
  EXPECT_EQ(model.decoder_fps(), 20);
  ASSERT_EQ(model.decoder(Part::kHand), nullptr);

  platform::ThreadPool pool(2);
  auto session = MotionSession::create(model, &pool);
  ASSERT_TRUE(session.ok()) << session.status().message();
  Generated g;
  std::vector<motion::SmplxFrame> buffer(static_cast<std::size_t>(session->queue_capacity()));
  g.tokens[0].reserve(256);
  g.frames.reserve(2048);
  {
    test_support::AllocationCounter counter(test_support::CountScope::kAllThreads);
    ASSERT_TRUE(session->begin(kSentence, options(6)).is_ok());
    StepResult step;
    do {
      ASSERT_TRUE(session->step(&step).is_ok());
      if (!step.motion_ended) g.tokens[0].push_back(step.tokens.body);
      EXPECT_EQ(step.tokens.hand, -1);
      const int n = session->take_frames(buffer.data(), static_cast<int>(buffer.size()));
      for (int i = 0; i < n; ++i) g.frames.push_back(buffer[static_cast<std::size_t>(i)]);
    } while (!step.motion_ended);
    EXPECT_EQ(counter.allocations(), 0u) << counter.bytes() << " bytes";
  }

  // Offline: the whole decode, denormalised, mapped to 260 at 30 fps, assembled body-only.
  const vq::DecoderModel* decoder = model.decoder(Part::kBody);
  auto decoded =
      vq::reference_decode(*decoder, g.tokens[0].data(), static_cast<int>(g.tokens[0].size()));
  ASSERT_TRUE(decoded.ok());
  std::vector<float> raw = std::move(decoded).value();
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const int c = static_cast<int>(i % motion::kHumanMl3dDim);
    raw[i] = raw[i] * decoder->stddev()[c] + decoder->mean()[c];
  }
  const int frames20 = static_cast<int>(raw.size()) / motion::kHumanMl3dDim;
  EXPECT_EQ(frames20, 4 * static_cast<int>(g.tokens[0].size()));
  const int rows = motion::humanml3d_body_frames_at_30fps(frames20);
  std::vector<float> body(static_cast<std::size_t>(rows) * motion::kBodyFeatureDim);
  ASSERT_TRUE(motion::humanml3d_to_body_features(raw.data(), frames20, body.data()).is_ok());
  std::vector<motion::SmplxFrame> offline(static_cast<std::size_t>(rows));
  ASSERT_TRUE(
      motion::assemble_sequence(skeleton, {}, body.data(), nullptr, nullptr, rows, offline.data())
          .is_ok());
  motion::settle_motion_end(offline.data(), rows, SessionOptions{}.end_settle_frames);
  expect_same_frames(g.frames, offline);
  // Hands and face at rest.
  for (const motion::SmplxFrame& f : g.frames) {
    EXPECT_EQ(f.left_hand_pose[3][1], 0.0f);
    EXPECT_EQ(f.expression[0], 0.0f);
  }
}

TEST(MotionSession, AHumanMl3dBodysTargetDurationCountsItsOwnFrameRate) {
  ASSERT_TRUE(humanml3d_tiny().ok());
  const motion::Skeleton skeleton = standin_skeleton();
  auto prepared = MotionModel::prepare(humanml3d_tiny().model(), &skeleton);
  ASSERT_TRUE(prepared.ok());
  auto session = MotionSession::create(*prepared.value(), nullptr);
  ASSERT_TRUE(session.ok());
  SessionOptions o;
  o.seed = 2;
  o.target_seconds = 2.0f;  // 40 frames at 20 fps: 10 tokens
  ASSERT_TRUE(session->begin(kSentence, o).is_ok());
  Generated g;
  run_to_end(&*session, &g);
  EXPECT_GE(session->tokens(), 7);  // END not before 3/4 of the budget
  EXPECT_LE(session->tokens(), 10);
  EXPECT_EQ(static_cast<int>(g.frames.size()),
            motion::humanml3d_body_frames_at_30fps(4 * session->tokens()));
}

}  // namespace
}  // namespace t2mx::session
