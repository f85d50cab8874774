// The parts of the tokenizer one by one: UTF-8 with replacement, Python's html.unescape, NFC,
// white space, Python's lower(), the byte alphabet, CLIP's word split and BPE on a small table.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <utf8proc.h>

#include "runtime/text/bpe_merge_table.h"
#include "runtime/text/byte_alphabet.h"
#include "runtime/text/clip_pre_tokenizer.h"
#include "runtime/text/clip_text_cleaning.h"
#include "runtime/text/ftfy_character_fixes.h"
#include "runtime/text/html_unescape.h"
#include "runtime/text/unicode_classes.h"
#include "runtime/text/utf8.h"

namespace t2mx {
namespace text {
namespace {

std::vector<int32_t> decode(const std::string& s, int32_t* replaced = nullptr) {
  std::vector<int32_t> out(s.size() + 1);
  const Utf8DecodeResult r = decode_utf8(reinterpret_cast<const uint8_t*>(s.data()), s.size(),
                                         out.data(), static_cast<int32_t>(out.size()));
  out.resize(static_cast<size_t>(r.code_points));
  if (replaced != nullptr) *replaced = r.replaced;
  return out;
}

std::string encode(const std::vector<int32_t>& cps) {
  std::string s;
  for (int32_t c : cps) {
    uint8_t b[4];
    s.append(reinterpret_cast<const char*>(b), static_cast<size_t>(encode_utf8(c, b)));
  }
  return s;
}

std::string unescape(const std::string& s) {
  const std::vector<int32_t> in = decode(s);
  std::vector<int32_t> out(in.size() + 1);
  const HtmlUnescapeResult r = html_unescape(in.data(), static_cast<int32_t>(in.size()), out.data(),
                                             static_cast<int32_t>(out.size()));
  out.resize(static_cast<size_t>(r.code_points));
  return encode(out);
}

std::string nfc(const std::string& s) {
  const std::vector<int32_t> in = decode(s);
  std::vector<int32_t> out(in.size() * kMaxCanonicalExpansion + 1);
  const CleaningResult r = normalize_nfc(in.data(), static_cast<int32_t>(in.size()), out.data(),
                                         static_cast<int32_t>(out.size()));
  out.resize(static_cast<size_t>(r.code_points));
  return encode(out);
}

std::string ftfy_fixes(const std::string& s) {
  const std::vector<int32_t> in = decode(s);
  std::vector<int32_t> out(s.size() + 1);
  const CleaningResult r = apply_ftfy_character_fixes(in.data(), static_cast<int32_t>(in.size()),
                                                      out.data(), static_cast<int32_t>(out.size()));
  out.resize(static_cast<size_t>(r.code_points));
  return encode(out);
}

std::string lower(const std::string& s) {
  const std::vector<int32_t> in = decode(s);
  std::vector<int32_t> out(in.size() * 2 + 1);
  const CleaningResult r = python_lower(in.data(), static_cast<int32_t>(in.size()), out.data(),
                                        static_cast<int32_t>(out.size()));
  out.resize(static_cast<size_t>(r.code_points));
  return encode(out);
}

std::vector<std::string> words(const std::string& s) {
  const std::vector<int32_t> cps = decode(s);
  ClipPreTokenizer splitter(cps.data(), static_cast<int32_t>(cps.size()));
  std::vector<std::string> out;
  Piece piece;
  while (splitter.next(&piece)) {
    std::string w =
        encode(std::vector<int32_t>(cps.begin() + piece.begin, cps.begin() + piece.end));
    if (piece.kind != PieceKind::kWord) w = "[" + w + "]";
    out.push_back(w);
  }
  return out;
}

TEST(Utf8, EachMaximalIllFormedSubpartBecomesOneReplacement) {
  int32_t replaced = 0;
  // Python:
  // b"a\xf0\x9f\x98b\xc0\xaf\xed\xa0\x80\xf4\x90\x80\x80\xe2\x82\xac".decode(errors="replace")
  const std::vector<int32_t> got = decode(
      "a\xF0\x9F\x98"
      "b\xC0\xAF\xED\xA0\x80\xF4\x90\x80\x80\xE2\x82\xAC",
      &replaced);
  const std::vector<int32_t> expected = {'a',    0xFFFD, 'b',    0xFFFD, 0xFFFD, 0xFFFD, 0xFFFD,
                                         0xFFFD, 0xFFFD, 0xFFFD, 0xFFFD, 0xFFFD, 0x20AC};
  EXPECT_EQ(got, expected);
  EXPECT_EQ(replaced, 10);
}

TEST(Utf8, DecodesEveryLengthAndRoundTrips) {
  const std::string s = "a\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80";
  EXPECT_EQ(decode(s), (std::vector<int32_t>{'a', 0xE9, 0x20AC, 0x1F600}));
  EXPECT_EQ(encode(decode(s)), s);
}

TEST(Utf8, PrefixNeverSplitsACharacter) {
  const auto* s = reinterpret_cast<const uint8_t*>(
      "ab\xE2\x82\xAC"
      "c");
  EXPECT_EQ(utf8_prefix_within(s, 6, 6), 6u);
  EXPECT_EQ(utf8_prefix_within(s, 6, 5), 5u);
  EXPECT_EQ(utf8_prefix_within(s, 6, 4), 2u);
  EXPECT_EQ(utf8_prefix_within(s, 6, 3), 2u);
  EXPECT_EQ(utf8_prefix_within(s, 6, 2), 2u);
}

TEST(HtmlUnescape, MatchesPythonsHtmlUnescape) {
  // Right-hand sides from Python 3.11: html.unescape(left).
  EXPECT_EQ(unescape("&amp;amp;"), "&amp;");
  EXPECT_EQ(unescape("&notit;"), "\xC2\xACit;");
  EXPECT_EQ(unescape("&AMP"), "&");
  EXPECT_EQ(unescape("&ampx"), "&x");
  EXPECT_EQ(unescape("&Aacute"), "\xC3\x81");
  EXPECT_EQ(unescape("&aacuteness"), "\xC3\xA1ness");
  EXPECT_EQ(unescape("&#65&#x42;&#X43"), "ABC");
  EXPECT_EQ(unescape("&#x;"), "&#x;");
  EXPECT_EQ(unescape("&#"), "&#");
  EXPECT_EQ(unescape("&"), "&");
  EXPECT_EQ(unescape("&nbsp;x"), "\xC2\xA0x");
  EXPECT_EQ(unescape("&#1114112;"), "\xEF\xBF\xBD");
  EXPECT_EQ(unescape("&#99999999999999999999999;"), "\xEF\xBF\xBD");
  EXPECT_EQ(unescape("&#xD800;"), "\xEF\xBF\xBD");
  EXPECT_EQ(unescape("&#150;"), "\xE2\x80\x93");
  EXPECT_EQ(unescape("&#128;"), "\xE2\x82\xAC");
  EXPECT_EQ(unescape("&#0;"), "\xEF\xBF\xBD");
  EXPECT_EQ(unescape("&#1;"), "");
  EXPECT_EQ(unescape("&#13;"), "\r");
  EXPECT_EQ(unescape("&foo;"), "&foo;");
  EXPECT_EQ(unescape("&;"), "&;");
  EXPECT_EQ(unescape("&lt;3"), "<3");
  EXPECT_EQ(unescape("a&amp;b&c"), "a&b&c");
  EXPECT_EQ(unescape("&NotNestedGreaterGreater;"), "\xE2\xAA\xA2\xCC\xB8");  // two code points
}

TEST(FtfyCharacterFixes, StraightenQuotesSplitLigaturesNormaliseWidthAndDropControls) {
  EXPECT_EQ(ftfy_fixes("it\xE2\x80\x99s \xE2\x80\x9Cok\xE2\x80\x9D \xCA\xBC"), "it's \"ok\" '");
  EXPECT_EQ(ftfy_fixes("\xEF\xAC\x81ne \xEF\xAC\x83x \xEF\xAC\x85"), "fine ffix \xC5\xBFt");
  EXPECT_EQ(ftfy_fixes("\xEF\xBC\xA1\xEF\xBC\x91\xEF\xBC\x81\xE3\x80\x80x"),
            "A1! x");                                     // Ａ１！ + U+3000
  EXPECT_EQ(ftfy_fixes("\xEF\xBD\xB6"), "\xE3\x82\xAB");  // halfwidth ｶ -> カ
  EXPECT_EQ(ftfy_fixes("\xC2\x91"
                       "a\xC2\x92 \xC2\x85 \xC2\x81"),
            "'a' \xE2\x80\xA6 \xC2\x81");  // C1 as cp1252
  EXPECT_EQ(ftfy_fixes(std::string("a\x00"
                                   "b\x0B"
                                   "c\x1C"
                                   "d\x7F"
                                   "e\xEF\xBB\xBF"
                                   "f\t\n",
                                   15)),
            "abcdef\t\n");
  EXPECT_EQ(ftfy_fixes("\x1B[1;31mred\x1B[0m \x1B[ x"), "red [ x");  // a lone ESC is a control
}

TEST(Nfc, ComposesReordersAndLeavesCompatibilityFormsAlone) {
  EXPECT_EQ(nfc("e\xCC\x81"), "\xC3\xA9");                     // e + acute -> é
  EXPECT_EQ(nfc("\xE1\x84\x80\xE1\x85\xA1"), "\xEA\xB0\x80");  // Hangul L + V -> 가
  // a + dot below (220) after acute (230) in the wrong order: reordered, then composed to ạ́.
  EXPECT_EQ(nfc("a\xCC\x81\xCC\xA3"), "\xE1\xBA\xA1\xCC\x81");
  EXPECT_EQ(nfc("\xEF\xAC\x81"), "\xEF\xAC\x81");  // ﬁ stays (compatibility, not canonical)
  EXPECT_EQ(nfc("\xE2\x84\xA6"), "\xCE\xA9");      // OHM SIGN -> Ω (a singleton)
}

TEST(Nfc, NoCodePointDecomposesIntoMoreThanTheStatedExpansion) {
  int32_t buffer[32];
  for (int32_t c = 0; c <= 0x10FFFF; ++c) {
    if (c >= 0xD800 && c <= 0xDFFF) continue;
    int boundclass = 0;
    const utf8proc_ssize_t n =
        utf8proc_decompose_char(c, buffer, 32, UTF8PROC_DECOMPOSE, &boundclass);
    ASSERT_LE(n, kMaxCanonicalExpansion) << "U+" << std::hex << c;
  }
}

TEST(WhiteSpace, RunsBecomeOneSpaceAndEndsAreStripped) {
  std::vector<int32_t> cps = decode(
      " \t a\n\r\n b\xE3\x80\x80\xC2\xA0"
      "c\xC2\x85 ");
  cps.resize(
      static_cast<size_t>(collapse_white_space(cps.data(), static_cast<int32_t>(cps.size()))));
  EXPECT_EQ(encode(cps), "a b c");
}

TEST(WhiteSpace, MatchesTheRegexModulesWhiteSpaceSet) {
  // \x1c..\x1f count for str.isspace() but not for regex's \s; zero width space is not space.
  EXPECT_FALSE(is_white_space(0x1C));
  EXPECT_FALSE(is_white_space(0x200B));
  EXPECT_TRUE(is_white_space(0x85));
  EXPECT_TRUE(is_white_space(0x205F));
}

TEST(PythonLower, MapsFullLowerCaseWithFinalSigma) {
  EXPECT_EQ(lower("LEFT Hand"), "left hand");
  EXPECT_EQ(lower("\xC3\x89T\xC3\x89"), "\xC3\xA9t\xC3\xA9");  // ÉTÉ -> été
  EXPECT_EQ(lower("\xC4\xB0"), "i\xCC\x87");                   // İ -> i + dot above
  EXPECT_EQ(lower("\xCE\x9F\xCE\x94\xCE\x9F\xCE\xA3"), "\xCE\xBF\xCE\xB4\xCE\xBF\xCF\x82");  // ΟΔΟΣ
  EXPECT_EQ(lower("\xCE\xA3"), "\xCF\x83");                      // lone Σ -> σ
  EXPECT_EQ(lower("\xCE\xA3\xCE\x91"), "\xCF\x83\xCE\xB1");      // ΣΑ: not final
  EXPECT_EQ(lower("\xCE\x91\xCE\xA3'."), "\xCE\xB1\xCF\x82'.");  // ignorable after
  EXPECT_EQ(lower("\xCE\x91\xCE\xA3'\xCE\x91"), "\xCE\xB1\xCF\x83'\xCE\xB1");
  EXPECT_EQ(lower("\xC7\x85"), "\xC7\x86");          // ǅ (title case) -> ǆ
  EXPECT_EQ(lower("\xE2\x85\xA0"), "\xE2\x85\xB0");  // Ⅰ -> ⅰ
}

TEST(ByteAlphabet, MatchesGpt2sBytesToUnicode) {
  EXPECT_EQ(byte_to_alphabet('a'), 'a');
  EXPECT_EQ(byte_to_alphabet(0x00), 0x100);
  EXPECT_EQ(byte_to_alphabet(' '), 0x120);  // the familiar "Ġ"
  EXPECT_EQ(byte_to_alphabet(0x7F), 0x121);
  EXPECT_EQ(byte_to_alphabet(0xA0), 0x142);
  EXPECT_EQ(byte_to_alphabet(0xAD), 0x143);
  EXPECT_EQ(byte_symbol_id('!'), 0);
  EXPECT_EQ(byte_symbol_id('a'), 64);
  EXPECT_EQ(byte_symbol_id(0xA1), 94);
  EXPECT_EQ(byte_symbol_id(0xFF), 187);
  EXPECT_EQ(byte_symbol_id(0x00), 188);
  EXPECT_EQ(byte_symbol_id(0xAD), 255);
  for (int b = 0; b < 256; ++b) {
    EXPECT_EQ(alphabet_to_byte(byte_to_alphabet(static_cast<uint8_t>(b))), b);
    EXPECT_EQ(symbol_id_byte(byte_symbol_id(static_cast<uint8_t>(b))), b);
  }
  EXPECT_EQ(alphabet_to_byte(' '), -1);
  EXPECT_EQ(alphabet_to_byte(0x144), -1);
}

TEST(ClipPreTokenizer, SplitsLikeClipsPattern) {
  EXPECT_EQ(words("the person's fingers wiggle... then"),
            (std::vector<std::string>{"the", "person", "'s", "fingers", "wiggle", "...", "then"}));
  EXPECT_EQ(words("spins 360, 10-15"),
            (std::vector<std::string>{"spins", "3", "6", "0", ",", "1", "0", "-", "1", "5"}));
  EXPECT_EQ(words("'''s don't we're 'x"),
            (std::vector<std::string>{"'''", "s", "don", "'t", "we", "'re", "'", "x"}));
  EXPECT_EQ(words("a<|endoftext|>b x!<|endoftext|>"),
            (std::vector<std::string>{"a", "[<|endoftext|>]", "b", "x", "!<|", "endoftext", "|>"}));
  EXPECT_EQ(words("caf\xC3\xA9 \xF0\x9F\x98\x80\xF0\x9F\x91\x8B!"),
            (std::vector<std::string>{"caf\xC3\xA9", "\xF0\x9F\x98\x80\xF0\x9F\x91\x8B!"}));
  // U+0345 matches no alternative and splits the letters around it; long s folds to s.
  EXPECT_EQ(words("x\xCD\x85y '\xC5\xBF"), (std::vector<std::string>{"x", "y", "'\xC5\xBF"}));
}

TEST(SplitClass, UsesUnicodeCategories) {
  EXPECT_EQ(split_class(0x4E2D), SplitClass::kLetter);  // 中
  EXPECT_EQ(split_class(0x2B0), SplitClass::kLetter);   // ʰ (Lm)
  EXPECT_EQ(split_class(0x301), SplitClass::kOther);    // combining acute (Mn)
  EXPECT_EQ(split_class(0xBD), SplitClass::kNumber);    // ½ (No)
  EXPECT_EQ(split_class(0x2167), SplitClass::kNumber);  // Ⅷ (Nl)
  EXPECT_EQ(split_class(0x663), SplitClass::kNumber);   // ٣ (Nd)
  EXPECT_EQ(split_class(0x1F600), SplitClass::kOther);  // 😀
  EXPECT_EQ(split_class(0x3000), SplitClass::kSpace);
  EXPECT_EQ(split_class(0x345), SplitClass::kUnmatched);
}

TEST(Bpe, MergesLowestRankFirstAndEveryOccurrenceLeftToRight) {
  // Symbols 1..3; (1,1) -> 10 rank 0; (10,1) -> 11 rank 1; (2,3) -> 12 rank 2.
  BpeMergeTable table(3);
  table.insert(1, 1, {0, 10});
  table.insert(10, 1, {1, 11});
  table.insert(2, 3, {2, 12});
  int32_t symbols[] = {1, 1, 1, 2, 3, 1, 1};
  int32_t ranks[7];
  const int32_t n = apply_bpe(table, symbols, ranks, 7);
  // 1 1 1 2 3 1 1 -> (1,1) everywhere, left first: 10 1 2 3 10 -> (10,1): 11 2 3 10 -> 11 12 10
  ASSERT_EQ(n, 3);
  EXPECT_EQ(symbols[0], 11);
  EXPECT_EQ(symbols[1], 12);
  EXPECT_EQ(symbols[2], 10);
  EXPECT_EQ(table.find(3, 2).rank, kNoMerge);
  table.insert(1, 1, {5, 10});  // a repeated pair keeps its later rank
  EXPECT_EQ(table.find(1, 1).rank, 5);
}

}  // namespace
}  // namespace text
}  // namespace t2mx
