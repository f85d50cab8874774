// Test fixtures of the text suite: the JSON-lines case files under tests/text/data (one
// {"text" | "utf8_hex": ..., "ids": [...]} object a line) and the shipped CLIP tokenizer.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/text/clip_tokenizer.h"

namespace t2mx {
namespace text {
namespace test {

struct TokenizerCase {
  std::string text;          // UTF-8 bytes (possibly ill-formed, from "utf8_hex")
  std::vector<int32_t> ids;  // with <|startoftext|> and <|endoftext|>
  int line = 0;
};

// The repository root (T2MX_SOURCE_DIR, set by ctest), or "." when unset.
std::string source_dir();

// Reads tests/text/data/<name>; fails the calling test (ADD_FAILURE) on a malformed line.
std::vector<TokenizerCase> read_cases(const std::string& name);

// CLIP's tokenizer from assets/clip/bpe_simple_vocab_16e6.txt.gz, loaded once per process.
ClipTokenizer& shipped_clip_tokenizer();

}  // namespace test
}  // namespace text
}  // namespace t2mx
