// The device GPT on the example models: text -> condition -> one token per branch per step,
// the same bits at any thread count and on every CPU path (a golden hash of the logits, checked
// by the x86-64 and the aarch64 builds and by every ISA variant), no heap allocation on any
// thread once the session exists, the planned arena bytes, and a clear status for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/core/sha256.h"
#include "runtime/gpt/gpt_session.h"
#include "runtime/gpt/token_generator.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::gpt {
namespace {

constexpr const char* kSentence = "a person walks forward and waves the right hand";

const testing::LoadedModel& tiny() {
  static const testing::LoadedModel* model =
      new testing::LoadedModel(testing::example_bytes("tiny", 1));
  return *model;
}

// Greedy generation of up to `steps` steps; every logit of every branch, in order.
std::vector<float> generate_logits(const GptModel& model, platform::ThreadPool* pool, int steps,
                                   std::vector<int>* body_tokens = nullptr,
                                   const char* text = kSentence) {
  auto session = GptSession::create(model, pool);
  EXPECT_TRUE(session.ok()) << session.status().message();
  TokenGenerator generator(&*session);
  SamplingOptions options;
  options.greedy = true;
  EXPECT_TRUE(generator.begin(text, options, 7).is_ok());
  std::vector<float> all;
  for (int i = 0; i < steps && !generator.ended(); ++i) {
    StepTokens tokens;
    StepLogits logits;
    EXPECT_TRUE(generator.next(&tokens, &logits).is_ok());
    for (int b = 0; b < logits.branches; ++b) {
      all.insert(all.end(), logits.branch[b], logits.branch[b] + logits.count);
    }
    if (body_tokens != nullptr) body_tokens->push_back(tokens.body);
  }
  return all;
}

std::string sha256_hex(const std::vector<float>& values) {
  Sha256 hash;
  hash.update(values.data(), values.size() * sizeof(float));
  char hex[65];
  hash.finish_hex(hex);
  return hex;
}

TEST(GptSession, StepsGiveFiniteLogitsForEveryBranch) {
  ASSERT_TRUE(tiny().ok()) << tiny().error();
  const GptModel& model = tiny().gpt();
  EXPECT_EQ(model.branches().size(), 3u);
  auto session = GptSession::create(model, nullptr);
  ASSERT_TRUE(session.ok()) << session.status().message();
  TextEncoding info;
  ASSERT_TRUE(session->begin(kSentence, &info).is_ok());
  EXPECT_GT(info.tokens, 0);
  EXPECT_FALSE(info.truncated);
  for (int i = 0; i < model.text().embed_dim; ++i)
    EXPECT_TRUE(std::isfinite(session->condition()[i]));
  StepLogits logits;
  ASSERT_TRUE(session->step(-1, &logits).is_ok());
  ASSERT_EQ(logits.branches, 3);
  ASSERT_EQ(logits.count, model.codebook_size() + 1);
  for (int b = 0; b < 3; ++b) {
    float spread = 0.0f;
    for (int i = 0; i < logits.count; ++i) {
      ASSERT_TRUE(std::isfinite(logits.branch[b][i]));
      spread = std::max(spread, std::fabs(logits.branch[b][i] - logits.branch[b][0]));
    }
    EXPECT_GT(spread, 0.0f) << "branch " << b << " gives the same logit for every token";
  }
  EXPECT_EQ(session->position(), 1);
  ASSERT_TRUE(session->step(3, &logits).is_ok());
  EXPECT_EQ(session->position(), 2);
}

TEST(GptSession, SameBitsOnOneTwoAndThreeThreads) {
  ASSERT_TRUE(tiny().ok());
  const std::vector<float> serial = generate_logits(tiny().gpt(), nullptr, 6);
  for (int threads : {2, 3}) {
    platform::ThreadPool pool(threads);
    const std::vector<float> parallel = generate_logits(tiny().gpt(), &pool, 6);
    ASSERT_EQ(serial.size(), parallel.size());
    EXPECT_EQ(std::memcmp(serial.data(), parallel.data(), serial.size() * sizeof(float)), 0)
        << threads << " threads";
  }
}

// The golden hash of the tiny example's logits (seed 1) for kSentence, greedy, 12 steps: the
// same on the reference, AVX2, AVX-512 VNNI, NEON and NEON dot-product paths, on x86-64 and on
// aarch64 (this suite runs under qemu-aarch64, with and without the dot product). Written once;
// a change here means the arithmetic of some kernel changed.
TEST(GptSession, LogitsMatchTheGoldenHashOnEveryCpuPath) {
  ASSERT_TRUE(tiny().ok());
  std::vector<int> tokens;
  const std::vector<float> logits = generate_logits(tiny().gpt(), nullptr, 12, &tokens);
  EXPECT_EQ(sha256_hex(logits), "24afe13c0f8248a5101553966e971134266b2d60dec71e42716f68956ccca528")
      << "body tokens:" << ::testing::PrintToString(tokens);
}

// The model the golden hash is computed on is itself the same file on every CPU (the writer's
// arithmetic is IEEE as written: -ffp-contract=off everywhere).
TEST(GptSession, ExampleModelBytesAreTheSameOnEveryCpu) {
  const std::vector<std::uint8_t> bytes = testing::example_bytes("tiny", 1);
  Sha256 hash;
  hash.update(bytes.data(), bytes.size());
  char hex[65];
  hash.finish_hex(hex);
  EXPECT_EQ(std::string(hex), "301a3316f12ca11aac388d4ae775ee5950619233cf327a7e82142cfa0b311b5f");
}

TEST(GptSession, NoHeapAllocationOnAnyThreadAfterCreation) {
  ASSERT_TRUE(tiny().ok());
  platform::ThreadPool pool(2);
  auto session = GptSession::create(tiny().gpt(), &pool);
  ASSERT_TRUE(session.ok());
  TokenGenerator generator(&*session);
  SamplingOptions options;  // categorical: the sampler's sorting and weights run too
  options.top_k = 5;
  options.top_p = 0.9f;
  Status begun, stepped;
  EXPECT_NO_HEAP_ALLOCATION_ON_ANY_THREAD({
    begun = generator.begin(kSentence, options, 3);
    for (int i = 0; i < 8 && !generator.ended(); ++i) {
      StepTokens tokens;
      stepped = generator.next(&tokens);
      if (!stepped.is_ok()) break;
    }
  });
  EXPECT_TRUE(begun.is_ok()) << begun.message();
  EXPECT_TRUE(stepped.is_ok()) << stepped.message();
}

// The arena one session needs, against the figure recorded when it was planned: a change that
// grows it more than 3 % fails here (and must be deliberate: update the figure).
TEST(GptSession, PlannedArenaBytesStayWithinThreePercentOfTheRecord) {
  ASSERT_TRUE(tiny().ok());
  const GptModel& model = tiny().gpt();
  const std::size_t planned = GptSession::required_bytes(model);
  constexpr std::size_t kRecordedTinyBytes = 593600;  // 2026-12-17, tiny example
  EXPECT_LE(planned, kRecordedTinyBytes + kRecordedTinyBytes * 3 / 100)
      << "planned " << planned << " bytes (KV caches " << model.kv_cache_bytes() << ")";
  EXPECT_GE(planned, model.kv_cache_bytes());
  // A session in the caller's buffer of exactly that size works; one byte less is refused.
  std::vector<std::uint8_t> storage(planned + 64);
  void* aligned =
      storage.data() + (64 - reinterpret_cast<std::uintptr_t>(storage.data()) % 64) % 64;
  EXPECT_TRUE(GptSession::create(model, aligned, planned, nullptr).ok());
  EXPECT_FALSE(GptSession::create(model, aligned, planned - 1, nullptr).ok());
}

TEST(GptSession, BadInputGetsAClearStatus) {
  ASSERT_TRUE(tiny().ok());
  const GptModel& model = tiny().gpt();
  auto session = GptSession::create(model, nullptr);
  ASSERT_TRUE(session.ok());
  StepLogits logits;
  EXPECT_EQ(session->step(-1, &logits).code(), StatusCode::kFailedPrecondition);
  for (const char* empty : {"", "   \n\t "}) {
    const Status s = session->begin(empty, nullptr);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << "'" << empty << "'";
    EXPECT_NE(std::string(s.message()).find("nothing to tokenize"), std::string::npos);
  }
  TextEncoding info;
  EXPECT_TRUE(session->begin("?!...,;", &info).is_ok()) << "punctuation is text CLIP tokenizes";
  EXPECT_GT(info.tokens, 0);
  const std::string long_text(10000, 'a');
  EXPECT_TRUE(session->begin(long_text + " walks", &info).is_ok());
  EXPECT_TRUE(info.input_truncated);
  std::string words;
  for (int i = 0; i < 100; ++i) words += "walk ";
  EXPECT_TRUE(session->begin(words, &info).is_ok());
  EXPECT_TRUE(info.truncated) << "100 words do not fit CLIP's 77 tokens";
  EXPECT_TRUE(session->begin("a person \xff\xfe walks", &info).is_ok());
  EXPECT_EQ(info.invalid_utf8_replaced, 2) << "two ill-formed bytes, two U+FFFD";

  ASSERT_TRUE(session->begin(kSentence, nullptr).is_ok());
  EXPECT_EQ(session->step(5, &logits).code(), StatusCode::kInvalidArgument) << "first step: -1";
  ASSERT_TRUE(session->step(-1, &logits).is_ok());
  EXPECT_EQ(session->step(-1, &logits).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(session->step(model.end_token(), &logits).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(session->step(model.codebook_size() + 1, &logits).code(), StatusCode::kInvalidArgument);
  // Up to the longest motion, then out of range.
  for (int i = 1; i < model.positions(); ++i) ASSERT_TRUE(session->step(0, &logits).is_ok()) << i;
  EXPECT_EQ(session->step(0, &logits).code(), StatusCode::kOutOfRange);
}

TEST(TokenGenerator, StopsAtTheLengthLimitAndNeverEndsFirst) {
  ASSERT_TRUE(tiny().ok());
  auto session = GptSession::create(tiny().gpt(), nullptr);
  ASSERT_TRUE(session.ok());
  TokenGenerator generator(&*session);
  SamplingOptions options;
  options.greedy = true;
  options.min_tokens = 3;
  options.max_tokens = 5;
  ASSERT_TRUE(generator.begin(kSentence, options, 1).is_ok());
  int steps = 0;
  StepTokens tokens;
  while (!generator.ended()) {
    ASSERT_TRUE(generator.next(&tokens).is_ok());
    if (steps < 3) {
      EXPECT_NE(tokens.body, tiny().gpt().end_token()) << "END before min_tokens";
    }
    ++steps;
  }
  EXPECT_LE(generator.tokens(), 5);
  EXPECT_TRUE(tokens.body_ended);
  EXPECT_EQ(generator.next(&tokens).code(), StatusCode::kFailedPrecondition);
  options.temperature = NAN;
  options.greedy = false;
  EXPECT_EQ(generator.begin(kSentence, options, 1).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::gpt
