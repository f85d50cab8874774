// Reading CLIP's merge list from its gzip file (bpe_simple_vocab_16e6.txt.gz, shipped in
// assets/clip/) with zlib, for tools and tests; the device gets the merges from the model file
// and uses ClipTokenizer::from_merges / from_merge_text directly. Library t2mx_text_file.
#pragma once

#include <cstddef>
#include <string>

#include "runtime/core/result.h"
#include "runtime/text/clip_tokenizer.h"

namespace t2mx {
namespace text {

// More text than this is refused while inflating (a gzip bomb would otherwise fill memory).
constexpr std::size_t kMaxVocabularyTextBytes = 64u << 20;

// The whole decompressed content of a gzip file (a plain, uncompressed file reads as is).
// Errors: anything but a regular file (kInvalidFile, without blocking on a FIFO), corrupt or
// truncated data, more than kMaxVocabularyTextBytes (kOutOfRange).
Result<std::string> read_gzip_file(const char* path);

// The merges of CLIP's merge file at `path` (read_gzip_file + merge_lines), as strings.
Result<std::vector<std::string>> read_clip_merges(const char* path,
                                                  int32_t max_merges = kClipMergeCount);

// A tokenizer from CLIP's merge file at `path`: read_gzip_file + from_merge_text.
Result<ClipTokenizer> load_clip_tokenizer(const char* path, const TokenizerOptions& options = {});

}  // namespace text
}  // namespace t2mx
