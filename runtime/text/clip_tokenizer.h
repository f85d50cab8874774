// ClipTokenizer: OpenAI CLIP's byte-level BPE tokenizer (simple_tokenizer.py), giving CLIP's
// ids: HTML unescaped twice, ftfy's character fixes (curly quotes, ligatures, widths, control
// characters), NFC, white space collapsed, Python's lower(), CLIP's word split, UTF-8 bytes
// through the byte alphabet, BPE with "</w>" on each word's last symbol. Not done: ftfy's
// mojibake repair (runtime/text/README.md lists every known gap).
//
// Ownership: a tokenizer owns its tables (built once, at creation, which allocates) and keeps no
// pointer to the merge list it was made from. encode() with an EncodeWorkspace is const and
// allocation-free, so one tokenizer can serve many sessions; the overload without a workspace
// uses the tokenizer's own (one caller at a time). decode() allocates (it is for debugging).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/text/bpe_merge_table.h"
#include "runtime/text/encode_workspace.h"

namespace t2mx {
namespace text {

inline constexpr int32_t kClipMergeCount = 48894;       // lines 2..48895 of CLIP's merge file
inline constexpr int32_t kClipContextLength = 77;       // CLIP's text context
inline constexpr int32_t kDefaultMaxInputBytes = 4096;  // input past this is cut (and flagged)

struct TokenizerOptions {
  // Merges taken from a merge list (CLIP uses the first 48,894 of its file); fewer is allowed.
  int32_t max_merges = kClipMergeCount;
  // Limit on input length for the tokenizer's own workspace.
  int32_t max_input_bytes = kDefaultMaxInputBytes;
};

struct EncodeResult {
  int32_t token_count = 0;            // ids written to ids_out
  bool tokens_truncated = false;      // the text has more ids than `capacity`; the first were kept
  bool input_truncated = false;       // only the first max_input_bytes of the text were encoded
  int32_t invalid_utf8_replaced = 0;  // ill-formed UTF-8 subsequences read as U+FFFD
};

// CLIP's 77-token context: <|startoftext|>, the text's ids, <|endoftext|>, then zeros.
struct ClipContext {
  int32_t ids[kClipContextLength] = {};
  int32_t length = 0;      // tokens before the zero padding (2..77)
  int32_t eot_index = 0;   // first <|endoftext|>: where CLIP takes its text feature (argmax)
  bool truncated = false;  // the text had more than 75 ids: 76 tokens kept, then <|endoftext|>
  bool input_truncated = false;
  int32_t invalid_utf8_replaced = 0;
};

// The merge lines of a merge list's text form (CLIP's file, decompressed): a first line holding
// "#version" is skipped, then at most `max_merges` lines, each a view into `text`.
std::vector<std::string_view> merge_lines(std::string_view text,
                                          int32_t max_merges = kClipMergeCount);

class ClipTokenizer {
 public:
  // From merges in rank order, each "left right" in the byte alphabet ("t h", "th e</w>").
  static Result<ClipTokenizer> from_merges(const std::string_view* merges, size_t count,
                                           const TokenizerOptions& options = {});
  // From the text form of a merge list, one merge a line (CLIP's file, decompressed): a first
  // line holding "#version" is skipped, then at most options.max_merges lines are read.
  static Result<ClipTokenizer> from_merge_text(std::string_view text,
                                               const TokenizerOptions& options = {});

  ClipTokenizer(ClipTokenizer&&) = default;
  ClipTokenizer& operator=(ClipTokenizer&&) = default;

  int32_t merge_count() const { return merge_count_; }
  int32_t vocab_size() const { return 512 + merge_count_ + 2; }    // 49,408 for CLIP
  int32_t start_of_text_id() const { return 512 + merge_count_; }  // 49406 for CLIP
  int32_t end_of_text_id() const { return 513 + merge_count_; }    // 49407 for CLIP

  // Encodes UTF-8 `text` (ill-formed bytes are replaced, never rejected) into at most
  // `capacity` ids, without the start and end tokens (CLIP's encode()). Text past the
  // workspace's max_input_bytes is cut at a character boundary. Never allocates. Errors only
  // for bad arguments (null pointers, negative capacity).
  Status encode(std::string_view text, EncodeWorkspace& workspace, int32_t* ids_out,
                int32_t capacity, EncodeResult* result) const;
  Status encode(std::string_view text, int32_t* ids_out, int32_t capacity, EncodeResult* result);

  // CLIP's tokenize(text, context_length=77, truncate=True). Never allocates.
  Status encode_context(std::string_view text, EncodeWorkspace& workspace,
                        ClipContext* context) const;
  Status encode_context(std::string_view text, ClipContext* context);

  // The text that `ids` stand for, as CLIP's decode(): bytes joined, read as UTF-8 with
  // replacement, each "</w>" made a space. Allocates. An id outside the vocabulary is an error.
  Result<std::string> decode(const int32_t* ids, size_t count) const;

 private:
  ClipTokenizer() = default;
  static Result<ClipTokenizer> build(const std::vector<std::string_view>& merges,
                                     const TokenizerOptions& options);

  int32_t merge_count_ = 0;
  BpeMergeTable merges_;
  // Bytes each id stands for (decode): id i is token_bytes_[token_offsets_[i] ..
  // token_offsets_[i + 1]), followed by "</w>" when ends_word_[i].
  std::vector<uint8_t> token_bytes_;
  std::vector<uint32_t> token_offsets_;
  std::vector<bool> ends_word_;
  EncodeWorkspace own_workspace_;
};

}  // namespace text
}  // namespace t2mx
