// The VQ decoders' two backends on one model, measured in one run (the machines are shared:
// compare the ratio, not the absolute figures): t2mx's own int8 kernels against XNNPACK's f32
// convolution, streaming a 50-token motion of every modality, with no pool and with a
// 2-thread pool. Counters: frames/s, the decoder state per session (XNNPACK's operators
// included) and the bytes prepared once per model. The model: $T2MX_DECODER_MODEL, else the
// bundled assets/models/t2mx-small.t2mx.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/model/model.h"
#include "runtime/vq/streaming_decoder.h"

namespace t2mx::vq {
namespace {

constexpr int kTokens = 50;

const model::Model* bench_model() {
  static std::optional<model::Model> model;
  static bool tried = false;
  if (!tried) {
    tried = true;
    const char* path = std::getenv("T2MX_DECODER_MODEL");
    const std::string file = path != nullptr ? path : T2MX_BUNDLED_MODEL;
    auto loaded = model::Model::load(file.c_str());
    if (!loaded.ok()) {
      std::fprintf(stderr, "decoder_benchmark: %s: %s\n", file.c_str(), loaded.status().message());
      return nullptr;
    }
    model.emplace(std::move(loaded).value());
  }
  return model ? &*model : nullptr;
}

void decode(benchmark::State& state, DecoderBackend backend) {
  const model::Model* m = bench_model();
  if (m == nullptr) {
    state.SkipWithError("no model (set T2MX_DECODER_MODEL)");
    return;
  }
  const int threads = static_cast<int>(state.range(0));
  std::optional<platform::ThreadPool> pool;
  if (threads > 1) pool.emplace(threads);
  struct Part {
    std::optional<DecoderModel> model;
    std::unique_ptr<std::uint8_t, void (*)(void*)> memory{nullptr, std::free};
    std::optional<StreamingDecoder> stream;
    std::vector<int> tokens;
  };
  std::vector<Part> parts;
  std::size_t state_bytes = 0, prepared_bytes = 0;
  for (const fb::Modality* modality : *m->file().modalities()) {
    auto prepared = DecoderModel::prepare(*modality, backend);
    if (!prepared.ok()) {
      state.SkipWithError(prepared.status().message());
      return;
    }
    Part& p = parts.emplace_back();
    p.model.emplace(std::move(prepared).value());
    const std::size_t bytes = StreamingDecoder::state_bytes(*p.model);
    p.memory.reset(static_cast<std::uint8_t*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64)));
    auto stream =
        StreamingDecoder::create(*p.model, p.memory.get(), bytes, pool ? &*pool : nullptr);
    if (!stream.ok()) {
      state.SkipWithError(stream.status().message());
      return;
    }
    p.stream.emplace(std::move(stream).value());
    std::mt19937 rng(1);
    std::uniform_int_distribution<int> d(0, p.model->codebook_size() - 1);
    for (int t = 0; t < kTokens; ++t) p.tokens.push_back(d(rng));
    state_bytes += bytes;
    prepared_bytes += p.model->prepared_bytes();
  }
  std::int64_t frames = 0;
  for (auto _ : state) {
    for (Part& p : parts) {
      p.stream->reset();
      for (int token : p.tokens) (void)p.stream->push(token, nullptr, nullptr);
      (void)p.stream->finish(nullptr, nullptr);
      frames += p.stream->released_frames();
    }
  }
  state.counters["frames/s"] = benchmark::Counter(
      static_cast<double>(frames) / static_cast<double>(parts.size()), benchmark::Counter::kIsRate);
  state.counters["state_MiB"] = static_cast<double>(state_bytes) / (1 << 20);
  state.counters["prepared_MiB"] = static_cast<double>(prepared_bytes) / (1 << 20);
}

void BM_DecodeOwnInt8(benchmark::State& state) {
  decode(state, DecoderBackend::kT2mx);
}
void BM_DecodeXnnpackF32(benchmark::State& state) {
  decode(state, DecoderBackend::kXnnpack);
}
BENCHMARK(BM_DecodeOwnInt8)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DecodeXnnpackF32)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace t2mx::vq

BENCHMARK_MAIN();
