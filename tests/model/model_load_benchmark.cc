// How long the loader's gate takes (identifier, version, flatbuffers Verifier, semantic check
// of every tensor) for the tiny and small example models, from bytes already in memory.
#include <benchmark/benchmark.h>

#include "runtime/model/model.h"
#include "tests/model/model_test_support.h"

namespace {

void verify_example(benchmark::State& state, const char* config) {
  const auto bytes = t2mx::converter::serialize_model(
      *t2mx::converter::make_example_model(t2mx::converter::example_config(config), 1));
  t2mx::model::testing::AlignedBytes aligned(bytes);
  for (auto _ : state) {
    auto model = t2mx::model::Model::load_from_bytes(aligned.data(), aligned.size());
    if (!model.ok()) state.SkipWithError(model.status().message());
    benchmark::DoNotOptimize(model.ok());
  }
  state.counters["file_bytes"] = static_cast<double>(bytes.size());
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * bytes.size()));
}

void BM_LoadFromBytesTiny(benchmark::State& state) {
  verify_example(state, "tiny");
}
void BM_LoadFromBytesSmall(benchmark::State& state) {
  verify_example(state, "small");
}
BENCHMARK(BM_LoadFromBytesTiny)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LoadFromBytesSmall)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
