// Fuzz target: CLIP's tokenizer. The first byte picks what the rest is: even, a text encoded
// with CLIP's real merges (assets/clip, loaded once) to ids, to the 77-token context, and
// decoded back; odd, a merge list the tokenizer is built from, then used on a fixed sentence.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string_view>

#include "runtime/text/clip_tokenizer.h"
#include "runtime/text/clip_vocabulary_file.h"
#include "runtime/text/encode_workspace.h"

namespace {

const t2mx::text::ClipTokenizer& clip() {
  static const std::unique_ptr<t2mx::text::ClipTokenizer> tokenizer = [] {
    const char* env = std::getenv("T2MX_CLIP_MERGES");
    const char* path = env != nullptr ? env : T2MX_CLIP_MERGES_PATH;
    t2mx::Result<t2mx::text::ClipTokenizer> loaded = t2mx::text::load_clip_tokenizer(path);
    if (!loaded.ok()) {
      std::fprintf(stderr, "fuzz_tokenizer: %s\n", loaded.status().message());
      std::abort();
    }
    return std::make_unique<t2mx::text::ClipTokenizer>(std::move(loaded).value());
  }();
  return *tokenizer;
}

void encode_everything(const t2mx::text::ClipTokenizer& tokenizer, std::string_view text) {
  static t2mx::text::EncodeWorkspace workspace = [] {
    t2mx::Result<t2mx::text::EncodeWorkspace> made =
        t2mx::text::EncodeWorkspace::create(t2mx::text::kDefaultMaxInputBytes);
    if (!made.ok()) std::abort();
    return std::move(made).value();
  }();
  int32_t ids[512];
  t2mx::text::EncodeResult result;
  if (tokenizer.encode(text, workspace, ids, 512, &result).is_ok()) {
    (void)tokenizer.decode(ids, static_cast<std::size_t>(result.token_count));
  }
  t2mx::text::ClipContext context;
  (void)tokenizer.encode_context(text, workspace, &context);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view rest(reinterpret_cast<const char*>(data + 1), size - 1);
  if ((data[0] & 1) == 0) {
    encode_everything(clip(), rest);
    return 0;
  }
  t2mx::Result<t2mx::text::ClipTokenizer> built = t2mx::text::ClipTokenizer::from_merge_text(rest);
  if (built.ok()) encode_everything(*built, "a person walks forward, then waves happily!");
  return 0;
}
