// Time to encode one typical motion prompt into CLIP's 77-token context (shipped vocabulary),
// and to build the tokenizer from the shipped file.
// Run: build/<dir>/tests/text/text_benchmark (T2MX_SOURCE_DIR=<repo> when run elsewhere).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

#include "runtime/text/clip_tokenizer.h"
#include "runtime/text/clip_vocabulary_file.h"

namespace {

const char* source_dir() {
  const char* dir = std::getenv("T2MX_SOURCE_DIR");
  return dir != nullptr ? dir : T2MX_DEFAULT_SOURCE_DIR;
}

void BM_EncodeContextTypicalSentence(benchmark::State& state) {
  const std::string path = std::string(source_dir()) + "/assets/clip/bpe_simple_vocab_16e6.txt.gz";
  t2mx::Result<t2mx::text::ClipTokenizer> tokenizer = t2mx::text::load_clip_tokenizer(path.c_str());
  if (!tokenizer.ok()) {
    state.SkipWithError(tokenizer.status().message());
    return;
  }
  t2mx::Result<t2mx::text::EncodeWorkspace> workspace =
      t2mx::text::EncodeWorkspace::create(t2mx::text::kDefaultMaxInputBytes);
  const std::string text =
      "a person steps forward to pick up the fruit from the tree with a happy face";
  t2mx::text::ClipContext context;
  for (auto _ : state) {
    const t2mx::Status status = tokenizer->encode_context(text, *workspace, &context);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(context.ids[0]);
  }
  state.counters["tokens"] = context.length;
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * text.size()));
}
BENCHMARK(BM_EncodeContextTypicalSentence)->Unit(benchmark::kMicrosecond);

// Building the tokenizer from the shipped gzip file (decompress, parse, tables), once per model.
void BM_LoadShippedTokenizer(benchmark::State& state) {
  const std::string path = std::string(source_dir()) + "/assets/clip/bpe_simple_vocab_16e6.txt.gz";
  for (auto _ : state) {
    t2mx::Result<t2mx::text::ClipTokenizer> tokenizer =
        t2mx::text::load_clip_tokenizer(path.c_str());
    if (!tokenizer.ok()) {
      state.SkipWithError(tokenizer.status().message());
      return;
    }
    benchmark::DoNotOptimize(tokenizer->vocab_size());
  }
}
BENCHMARK(BM_LoadShippedTokenizer)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
