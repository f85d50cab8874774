// gpt_benchmark: the device GPT at the paper's size (t2mx-convert example --config paper, made in
// memory: 114.5 M int8 GPT weights, a CLIP ViT-B/32-size text tower), on 1 and 2 threads.
//   Step/threads:T   ms per token over a 64-token generation (positions 0..63), the int8 floor
//                    (the bytes of the weights one step streams / the read bandwidth measured in
//                    this process with T threads just before), their ratio, dispatches per token.
//   TextEncode/T     ms to encode a 12-word prompt, against the same linear products run alone.
// Figures are printed, never checked: the machine is shared and noisy; compare ratios.
//
//   StepFile/PATH/T  Step's figures for each model file in T2MX_BENCH_MODELS (comma-separated).
//
//   build/host-release/tests/gpt/gpt_benchmark [--benchmark_filter=Step]
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "platform/thread_pool.h"
#include "runtime/gpt/gpt_session.h"
#include "tests/gpt/gpt_test_support.h"
#include "tests/kernels/read_bandwidth.h"

namespace t2mx::gpt {
namespace {

constexpr const char* kPrompt =
    "a man walks forward slowly then picks up a box with a horrified face";  // 12 words

const testing::LoadedModel& paper() {
  static const testing::LoadedModel* model = [] {
    std::fprintf(stderr, "gpt_benchmark: building the paper-size example model...\n");
    return new testing::LoadedModel(testing::example_bytes("paper", 1));
  }();
  return *model;
}

// Bytes of weights a layer streams per use (int8 1, fp16 2, fp32 4 per weight).
double layer_bytes(const DenseLayer& l) {
  return static_cast<double>(l.in()) * l.out() * (l.int8() ? 1.0 : 4.0);
}
double blocks_bytes(const std::vector<BlockLayers>& blocks) {
  double bytes = 0;
  for (const BlockLayers& b : blocks) {
    for (const DenseLayer* l : {&b.query, &b.key, &b.value, &b.out, &b.fc, &b.proj})
      bytes += layer_bytes(*l);
  }
  return bytes;
}
double step_weight_bytes(const GptModel& m) {
  double bytes = blocks_bytes(m.base_blocks());
  for (const BranchLayers& b : m.branches()) bytes += blocks_bytes(b.blocks) + layer_bytes(b.head);
  return bytes;
}

double bandwidth(int threads) {
  static std::vector<std::uint8_t> probe(std::size_t{512} << 20, 1);
  platform::ThreadPool pool(threads);
  return kernels::bench::measure_read_bandwidth(probe.data(), probe.size(), pool, 3);
}

// ms per token of `model` over a 64-token generation on `threads` threads.
void step_figures(benchmark::State& state, const GptModel& model, int threads) {
  platform::ThreadPool pool(threads);
  auto session = GptSession::create(model, threads > 1 ? &pool : nullptr);
  if (!session.ok()) {
    state.SkipWithError(session.status().message());
    return;
  }
  const double floor_s = step_weight_bytes(model) / bandwidth(threads);
  constexpr int kTokens = 64;
  double seconds = 0;
  std::uint64_t dispatches = 0;
  for (auto _ : state) {
    if (!session->begin(kPrompt, nullptr).is_ok()) state.SkipWithError("begin failed");
    const std::uint64_t d0 = pool.dispatch_count();
    const auto t0 = std::chrono::steady_clock::now();
    StepLogits logits;
    for (int t = 0; t < kTokens; ++t) {
      if (!session->step(t == 0 ? -1 : (t * 37) % model.codebook_size(), &logits).is_ok()) {
        state.SkipWithError("step failed");
        break;
      }
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    dispatches += pool.dispatch_count() - d0;
  }
  const double tokens = static_cast<double>(state.iterations()) * kTokens;
  state.counters["ms_per_token"] = seconds * 1e3 / tokens;
  state.counters["floor_ms"] = floor_s * 1e3;
  state.counters["x_floor"] = seconds / tokens / floor_s;
  state.counters["weight_MB"] = step_weight_bytes(model) * 1e-6;
  state.counters["dispatches_per_token"] = static_cast<double>(dispatches) / tokens;
}

void BM_Step(benchmark::State& state) {
  step_figures(state, paper().gpt(), static_cast<int>(state.range(0)));
}

void BM_TextEncode(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const GptModel& model = paper().gpt();
  platform::ThreadPool pool(threads);
  platform::ThreadPool* p = threads > 1 ? &pool : nullptr;
  auto session = GptSession::create(model, p);
  TextEncoding info;
  if (!session.ok() || !session->begin(kPrompt, &info).is_ok()) {
    state.SkipWithError("session");
    return;
  }
  const int rows = info.tokens + 2;  // SOT .. EOT
  // The same linear products alone, on the same rows.
  const TextEncoderLayers& t = model.text();
  std::vector<float> x(static_cast<std::size_t>(rows) * t.ff, 0.1f), y(x.size());
  std::vector<std::int8_t> q8(DenseLayer::quantized_bytes(rows, t.ff));
  std::vector<float> scales(static_cast<std::size_t>(rows));
  double products_s = 0, encode_s = 0;
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    if (!session->begin(kPrompt, nullptr).is_ok()) state.SkipWithError("begin failed");
    encode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    t0 = std::chrono::steady_clock::now();
    for (const BlockLayers& b : t.blocks) {
      for (const DenseLayer* l : {&b.query, &b.key, &b.value, &b.out, &b.fc, &b.proj}) {
        l->run(x.data(), rows, {q8.data(), scales.data()}, y.data(), p);
      }
    }
    products_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["rows"] = rows;
  state.counters["encode_ms"] = encode_s * 1e3 / n;
  state.counters["products_alone_ms"] = products_s * 1e3 / n;
  state.counters["x_products"] = encode_s / products_s;
}

BENCHMARK(BM_Step)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_TextEncode)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(5);

// T2MX_BENCH_MODELS=A.t2mx,B.t2mx adds StepFile/<path>/threads:1 and :2 for each file, e.g.
// the same run converted with --activations dynamic and static: compare their ratio.
void register_file_benchmarks() {
  const char* list = std::getenv("T2MX_BENCH_MODELS");
  if (list == nullptr) return;
  std::string rest = list;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string path = rest.substr(0, comma);
    rest = comma == std::string::npos ? "" : rest.substr(comma + 1);
    if (path.empty()) continue;
    std::ifstream in(path, std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                          std::istreambuf_iterator<char>());
    const auto* model = new testing::LoadedModel(bytes);  // lives as long as the process
    if (!model->ok()) {
      std::fprintf(stderr, "gpt_benchmark: %s: %s\n", path.c_str(), model->error().c_str());
      continue;
    }
    for (int threads : {1, 2}) {
      benchmark::RegisterBenchmark(
          ("StepFile/" + path + "/threads:" + std::to_string(threads)).c_str(),
          [model, threads](benchmark::State& state) { step_figures(state, model->gpt(), threads); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->Iterations(20);
    }
  }
}

}  // namespace
}  // namespace t2mx::gpt

int main(int argc, char** argv) {
  t2mx::gpt::register_file_benchmarks();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
