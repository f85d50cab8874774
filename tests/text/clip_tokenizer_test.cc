// ClipTokenizer end to end: CLIP's own ids for every fixture line, the 77-token context,
// truncation, decode, bad merge lists, and encode without heap allocation.
#include "runtime/text/clip_tokenizer.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.h"
#include "tests/text/tokenizer_cases.h"

namespace t2mx {
namespace text {
namespace {

using test::read_cases;
using test::shipped_clip_tokenizer;

// <|startoftext|> + encode(text) + <|endoftext|>, with room for every id.
std::vector<int32_t> encode_with_specials(const ClipTokenizer& tokenizer, const std::string& text,
                                          EncodeResult* result = nullptr) {
  Result<EncodeWorkspace> workspace = EncodeWorkspace::create(kDefaultMaxInputBytes);
  EXPECT_TRUE(workspace.ok());
  std::vector<int32_t> ids(20000);
  EncodeResult local;
  EncodeResult* r = result != nullptr ? result : &local;
  const Status status =
      tokenizer.encode(text, *workspace, ids.data(), static_cast<int32_t>(ids.size()), r);
  EXPECT_TRUE(status.is_ok()) << status.message();
  EXPECT_FALSE(r->tokens_truncated);
  ids.resize(static_cast<size_t>(r->token_count));
  ids.insert(ids.begin(), tokenizer.start_of_text_id());
  ids.push_back(tokenizer.end_of_text_id());
  return ids;
}

TEST(ClipTokenizer, ShippedVocabularyHasClipsSizeAndSpecialIds) {
  const ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  EXPECT_EQ(tokenizer.merge_count(), 48894);
  EXPECT_EQ(tokenizer.vocab_size(), 49408);
  EXPECT_EQ(tokenizer.start_of_text_id(), 49406);
  EXPECT_EQ(tokenizer.end_of_text_id(), 49407);
}

TEST(ClipTokenizer, ReproducesEveryIdOfClipsOwnTokenizer) {
  const std::vector<test::TokenizerCase> cases = read_cases("clip_tokenizer_cases.jsonl");
  ASSERT_GE(cases.size(), 14u);
  for (const test::TokenizerCase& c : cases) {
    EXPECT_EQ(encode_with_specials(shipped_clip_tokenizer(), c.text), c.ids)
        << "clip_tokenizer_cases.jsonl:" << c.line << " " << c.text;
  }
}

TEST(ClipTokenizer, ReproducesReferenceIdsForPunctuationNumbersScriptsEmojiEntitiesAndBadUtf8) {
  const std::vector<test::TokenizerCase> cases = read_cases("reference_cases.jsonl");
  ASSERT_GE(cases.size(), 25u);
  for (const test::TokenizerCase& c : cases) {
    EXPECT_EQ(encode_with_specials(shipped_clip_tokenizer(), c.text), c.ids)
        << "reference_cases.jsonl:" << c.line << " " << c.text;
  }
}

TEST(ClipTokenizer, ContextIsStartIdsEndThenZerosWithEndIndex) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  ClipContext context;
  ASSERT_TRUE(tokenizer.encode_context("a man walks.", &context).is_ok());
  const int32_t expected[] = {49406, 320, 786, 8192, 269, 49407};
  ASSERT_EQ(context.length, 6);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(context.ids[i], expected[i]) << i;
  for (int i = 6; i < kClipContextLength; ++i) EXPECT_EQ(context.ids[i], 0) << i;
  EXPECT_EQ(context.eot_index, 5);
  EXPECT_FALSE(context.truncated);
  EXPECT_FALSE(context.input_truncated);
}

TEST(ClipTokenizer, EmptyTextGivesStartAndEndOnly) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  ClipContext context;
  ASSERT_TRUE(tokenizer.encode_context("  \t ", &context).is_ok());
  EXPECT_EQ(context.length, 2);
  EXPECT_EQ(context.ids[0], 49406);
  EXPECT_EQ(context.ids[1], 49407);
  EXPECT_EQ(context.ids[2], 0);
  EXPECT_EQ(context.eot_index, 1);
}

TEST(ClipTokenizer, LongTextIsCutTo76TokensThenEndOfTextWithFlag) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  std::string text;
  for (int i = 0; i < 10; ++i) text += "the person walks forward slowly, turns around and waves. ";
  const std::vector<int32_t> full = encode_with_specials(tokenizer, text);
  ASSERT_GT(full.size(), 77u);
  ClipContext context;
  ASSERT_TRUE(tokenizer.encode_context(text, &context).is_ok());
  EXPECT_TRUE(context.truncated);
  EXPECT_EQ(context.length, 77);
  EXPECT_EQ(context.eot_index, 76);
  EXPECT_EQ(context.ids[76], 49407);
  for (int i = 0; i < 76; ++i) EXPECT_EQ(context.ids[i], full[static_cast<size_t>(i)]) << i;
}

TEST(ClipTokenizer, TextOfExactly75IdsFitsWithoutTruncation) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  std::string text;
  for (int i = 0; i < 75; ++i) text += "a ";  // "a" is one id
  ClipContext context;
  ASSERT_TRUE(tokenizer.encode_context(text, &context).is_ok());
  EXPECT_FALSE(context.truncated);
  EXPECT_EQ(context.length, 77);
  EXPECT_EQ(context.ids[75], 320);
  EXPECT_EQ(context.ids[76], 49407);
  ASSERT_TRUE(tokenizer.encode_context(text + "a", &context).is_ok());
  EXPECT_TRUE(context.truncated);
  EXPECT_EQ(context.ids[76], 49407);
}

TEST(ClipTokenizer, EndIndexIsTheFirstEndOfTextAsClipsArgmaxTakesIt) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  ClipContext context;
  ASSERT_TRUE(tokenizer.encode_context("hello <|endoftext|> world", &context).is_ok());
  EXPECT_EQ(context.length, 5);
  EXPECT_EQ(context.ids[2], 49407);
  EXPECT_EQ(context.eot_index, 2);
}

TEST(ClipTokenizer, CapacityCutsIdsAndSaysSo) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  int32_t ids[3] = {-1, -1, -1};
  EncodeResult result;
  ASSERT_TRUE(tokenizer.encode("a man picks up something", ids, 3, &result).is_ok());
  EXPECT_EQ(result.token_count, 3);
  EXPECT_TRUE(result.tokens_truncated);
  EXPECT_EQ(ids[0], 320);
  EXPECT_EQ(ids[1], 786);
  EXPECT_EQ(ids[2], 8551);
  ASSERT_TRUE(tokenizer.encode("a man", nullptr, 0, &result).is_ok());
  EXPECT_EQ(result.token_count, 0);
  EXPECT_TRUE(result.tokens_truncated);
}

TEST(ClipTokenizer, InputPastTheByteLimitIsCutAtACharacterAndFlagged) {
  Result<EncodeWorkspace> workspace = EncodeWorkspace::create(16);
  ASSERT_TRUE(workspace.ok());
  // 15 ASCII bytes then "é" (2 bytes): the limit falls inside "é", which is dropped whole.
  const std::string text = "aaaaaaaaaaaaaa \xC3\xA9 more";
  int32_t ids[32];
  EncodeResult result;
  ASSERT_TRUE(shipped_clip_tokenizer().encode(text, *workspace, ids, 32, &result).is_ok());
  EXPECT_TRUE(result.input_truncated);
  EXPECT_EQ(result.invalid_utf8_replaced, 0);
  const std::vector<int32_t> expected =
      encode_with_specials(shipped_clip_tokenizer(), "aaaaaaaaaaaaaa ");
  ASSERT_EQ(result.token_count + 2, static_cast<int32_t>(expected.size()));
  for (int32_t i = 0; i < result.token_count; ++i) EXPECT_EQ(ids[i], expected[1 + i]);
}

TEST(ClipTokenizer, IllFormedUtf8IsReplacedAndCounted) {
  EncodeResult result;
  const std::vector<int32_t> ids =
      encode_with_specials(shipped_clip_tokenizer(), "a \xFF b \xE2\x82 c \xED\xA0\x80", &result);
  EXPECT_EQ(result.invalid_utf8_replaced, 5);  // FF; E2 82; ED; A0; 80
  EXPECT_EQ(ids, encode_with_specials(shipped_clip_tokenizer(),
                                      "a \xEF\xBF\xBD b \xEF\xBF\xBD c \xEF\xBF\xBD\xEF\xBF\xBD"
                                      "\xEF\xBF\xBD"));
}

TEST(ClipTokenizer, VeryLongInputOfOneWordEncodesWithinTheLimit) {
  std::string text(kDefaultMaxInputBytes + 100, 'q');
  EncodeResult result;
  const std::vector<int32_t> ids = encode_with_specials(shipped_clip_tokenizer(), text, &result);
  EXPECT_TRUE(result.input_truncated);
  EXPECT_GT(ids.size(), 2u);
  Result<std::string> decoded = shipped_clip_tokenizer().decode(ids.data() + 1, ids.size() - 2);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded.value(), std::string(kDefaultMaxInputBytes, 'q') + " ");
}

TEST(ClipTokenizer, DecodeJoinsBytesAndTurnsWordEndsIntoSpaces) {
  const std::vector<int32_t> ids =
      encode_with_specials(shipped_clip_tokenizer(), "Naïve café, 😀 waves!");
  Result<std::string> text = shipped_clip_tokenizer().decode(ids.data(), ids.size());
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(text.value(), "<|startoftext|>naïve café , 😀 waves ! <|endoftext|>");
}

TEST(ClipTokenizer, DecodeRejectsAnIdOutsideTheVocabularyNamingIt) {
  const int32_t ids[] = {320, 49408};
  Result<std::string> text = shipped_clip_tokenizer().decode(ids, 2);
  ASSERT_FALSE(text.ok());
  EXPECT_EQ(text.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(text.status().message()).find("ids[1] = 49408"), std::string::npos)
      << text.status().message();
}

TEST(ClipTokenizer, InMemoryMergeListAndTextFormGiveTheSameIds) {
  // A small vocabulary: ids 512.. are "lo", "low", "er</w>", "lower</w>", "ne", "new</w>".
  const std::string_view merges[] = {"l o", "lo w", "e r</w>", "low er</w>", "n e", "ne w</w>"};
  Result<ClipTokenizer> from_list = ClipTokenizer::from_merges(merges, 6);
  ASSERT_TRUE(from_list.ok()) << from_list.status().message();
  EXPECT_EQ(from_list->merge_count(), 6);
  EXPECT_EQ(from_list->start_of_text_id(), 518);
  EXPECT_EQ(from_list->end_of_text_id(), 519);

  int32_t ids[8];
  EncodeResult result;
  ASSERT_TRUE(from_list->encode("lower low new", ids, 8, &result).is_ok());
  ASSERT_EQ(result.token_count, 4);
  EXPECT_EQ(ids[0], 515);              // lower: lo, low, er</w>, then lower</w>
  EXPECT_EQ(ids[1], 512);              // low: lo, then no merge with w</w>
  EXPECT_EQ(ids[2], 'w' - '!' + 256);  // w</w>
  EXPECT_EQ(ids[3], 517);              // new: ne, new</w>

  const std::string text = "#version: 0.2\nl o\nlo w\ne r</w>\nlow er</w>\nn e\nne w</w>\n";
  Result<ClipTokenizer> from_text = ClipTokenizer::from_merge_text(text);
  ASSERT_TRUE(from_text.ok()) << from_text.status().message();
  EXPECT_EQ(from_text->merge_count(), 6);
  int32_t text_ids[8];
  ASSERT_TRUE(from_text->encode("lower low new", text_ids, 8, &result).is_ok());
  ASSERT_EQ(result.token_count, 4);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(text_ids[i], ids[i]) << i;

  // max_merges keeps the first merges only: "lower" stops at low + er</w>.
  TokenizerOptions first_three;
  first_three.max_merges = 3;
  Result<ClipTokenizer> limited = ClipTokenizer::from_merge_text(text, first_three);
  ASSERT_TRUE(limited.ok()) << limited.status().message();
  EXPECT_EQ(limited->merge_count(), 3);
  ASSERT_TRUE(limited->encode("lower", text_ids, 8, &result).is_ok());
  ASSERT_EQ(result.token_count, 2);
  EXPECT_EQ(text_ids[0], 513);
  EXPECT_EQ(text_ids[1], 514);
}

TEST(ClipTokenizer, MergeListWithAMalformedLineIsRejectedNamingIt) {
  const std::string_view one_symbol[] = {"l o", "lo"};
  Result<ClipTokenizer> a = ClipTokenizer::from_merges(one_symbol, 2);
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.status().code(), StatusCode::kInvalidFile);
  EXPECT_NE(std::string(a.status().message()).find("merges[1]"), std::string::npos);

  const std::string_view unknown[] = {"l o", "lo zz"};
  Result<ClipTokenizer> b = ClipTokenizer::from_merges(unknown, 2);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(std::string(b.status().message()).find("'zz'"), std::string::npos)
      << b.status().message();
}

TEST(ClipTokenizer, BadArgumentsAreStatusesNotCrashes) {
  ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  EncodeResult result;
  EXPECT_EQ(tokenizer.encode("a", nullptr, 4, &result).code(), StatusCode::kInvalidArgument);
  int32_t ids[4];
  EXPECT_EQ(tokenizer.encode("a", ids, -1, &result).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(tokenizer.encode("a", ids, 4, nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(tokenizer.encode_context("a", nullptr).code(), StatusCode::kInvalidArgument);
  EXPECT_FALSE(EncodeWorkspace::create(0).ok());
  uint32_t small[4];
  EXPECT_FALSE(EncodeWorkspace::bind(small, sizeof(small), 64).ok());
}

TEST(ClipTokenizer, WorkspaceInCallerMemoryGivesTheSameIds) {
  std::vector<uint32_t> memory(EncodeWorkspace::required_bytes(256) / 4);
  Result<EncodeWorkspace> workspace = EncodeWorkspace::bind(memory.data(), memory.size() * 4, 256);
  ASSERT_TRUE(workspace.ok()) << workspace.status().message();
  ClipContext bound;
  ASSERT_TRUE(shipped_clip_tokenizer()
                  .encode_context("a person waves with the LEFT hand", *workspace, &bound)
                  .is_ok());
  const std::vector<int32_t> expected =
      encode_with_specials(shipped_clip_tokenizer(), "a person waves with the LEFT hand");
  ASSERT_EQ(bound.length, static_cast<int32_t>(expected.size()));
  for (int32_t i = 0; i < bound.length; ++i) EXPECT_EQ(bound.ids[i], expected[i]);
}

TEST(ClipTokenizer, EncodeMakesNoHeapAllocation) {
  const ClipTokenizer& tokenizer = shipped_clip_tokenizer();
  Result<EncodeWorkspace> workspace = EncodeWorkspace::create(kDefaultMaxInputBytes);
  ASSERT_TRUE(workspace.ok());
  const std::string text =
      "A person waves with the LEFT hand &amp; smiles — naïve café 😀 ΟΔΟΣ İ \xFF "
      "<|endoftext|> " +
      std::string(5000, 'z');
  ClipContext context;
  int32_t ids[256];
  EncodeResult result;
  Status status;
  EXPECT_NO_HEAP_ALLOCATION(status = tokenizer.encode_context(text, *workspace, &context));
  EXPECT_TRUE(status.is_ok());
  EXPECT_TRUE(context.truncated);
  EXPECT_NO_HEAP_ALLOCATION(status = tokenizer.encode(text, *workspace, ids, 256, &result));
  EXPECT_TRUE(status.is_ok());
  EXPECT_TRUE(result.input_truncated);
}

}  // namespace
}  // namespace text
}  // namespace t2mx

namespace t2mx {
namespace text {
namespace {

TEST(ClipTokenizer, RandomBytesGiveValidIdsWithinCapacityAndNeverFail) {
  ClipTokenizer& tokenizer = test::shipped_clip_tokenizer();
  uint32_t state = 12345;
  auto next = [&state] {
    state = state * 1664525u + 1013904223u;  // fixed LCG: the same inputs on every run
    return state >> 8;
  };
  const char* const pieces[] = {"&amp;",    "&#x", "<|endoftext|>", "\xCE\xA3",
                                "\xC4\xB0", "'s",  "\xE2\x80\x99",  "\xEF\xAC\x81",
                                "\x1B[",    " ",   "\xCD\x85"};
  int32_t ids[96];
  for (int round = 0; round < 300; ++round) {
    std::string text;
    const uint32_t length = next() % 300;
    while (text.size() < length) {
      if (next() % 4 == 0) {
        text += pieces[next() % (sizeof(pieces) / sizeof(pieces[0]))];
      } else {
        text += static_cast<char>(next() & 0xFF);
      }
    }
    EncodeResult result;
    const int32_t capacity = static_cast<int32_t>(next() % 96);
    ASSERT_TRUE(tokenizer.encode(text, ids, capacity, &result).is_ok());
    ASSERT_LE(result.token_count, capacity);
    for (int32_t i = 0; i < result.token_count; ++i) {
      ASSERT_GE(ids[i], 0);
      ASSERT_LT(ids[i], tokenizer.vocab_size());
    }
    ASSERT_TRUE(tokenizer.decode(ids, static_cast<size_t>(result.token_count)).ok());
  }
}

TEST(ClipTokenizer, LongestWordOfRandomLettersEncodesAndDecodesBack) {
  // 4096 letters with few repeated pairs: the most merge rounds one word can need.
  std::string word;
  uint32_t state = 7;
  while (word.size() < static_cast<size_t>(kDefaultMaxInputBytes)) {
    state = state * 1664525u + 1013904223u;
    word += static_cast<char>('a' + (state >> 16) % 26);
  }
  EncodeResult result;
  const std::vector<int32_t> ids =
      encode_with_specials(test::shipped_clip_tokenizer(), word, &result);
  EXPECT_FALSE(result.input_truncated);
  Result<std::string> decoded =
      test::shipped_clip_tokenizer().decode(ids.data() + 1, ids.size() - 2);
  ASSERT_TRUE(decoded.ok());
  EXPECT_EQ(decoded.value(), word + " ");
}

}  // namespace
}  // namespace text
}  // namespace t2mx
