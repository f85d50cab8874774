// kernels_benchmark: int8 linear layers as token generation and prefill use them, with the
// figures that say whether they run at the memory's speed. Per case: ms per product, weight
// GB/s, that as a fraction of the read bandwidth measured in this same process with the
// same thread count (AVX2 loads over 512 MiB), int8 GOPS, and thread-pool dispatches per
// product. The LayerSequence cases cycle 1-row products over 128 MiB of layers (more than
// the last-level cache), XNNPACK's qc8 path against t2mx's own kernel; SequenceInterleaved
// runs those and a bandwidth pass in turn within each iteration, so its ratios hold on a
// shared machine whose speed changes from second to second.
//
//   build/<dir>/tests/kernels/kernels_benchmark [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "platform/clock.h"
#include "platform/thread_pool.h"
#include "runtime/kernels/cpu_features.h"
#include "runtime/kernels/dispatch.h"
#include "runtime/kernels/kernels.h"
#include "runtime/kernels/linear_int8.h"
#include "runtime/kernels/reference/activations.h"
#include "runtime/kernels/reference/attention_step.h"
#include "runtime/kernels/reference/layer_norm.h"
#include "runtime/kernels/reference/softmax.h"
#include "tests/kernels/read_bandwidth.h"

namespace t2mx::kernels::bench {
namespace {

double g_read_bandwidth[3] = {0.0, 0.0, 0.0};  // bytes/s by thread count (1, 2)
const std::uint8_t* g_probe = nullptr;         // the bandwidth probe's buffer
constexpr std::size_t kProbeBytes = std::size_t{512} << 20;

// Static per-tensor int8 -> int8 (what XNNPACK's qc8 op does) or dynamic per-row int8 ->
// fp32 (what the GPT uses; own kernels only).
enum class Mode { kStaticInt8, kDynamicFp32 };

struct LayerWeights {
  int in = 0, out = 0;
  std::vector<std::int8_t> weights;
  std::vector<float> scales;
  std::vector<std::int32_t> bias_q;
  std::vector<float> bias;
};

LayerWeights make_weights(int in, int out, std::uint32_t seed) {
  LayerWeights w;
  w.in = in;
  w.out = out;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> value(-127, 127);
  w.weights.resize(static_cast<std::size_t>(in) * out);
  for (auto& v : w.weights) v = static_cast<std::int8_t>(value(rng));
  w.scales.assign(out, 0.01f);
  w.bias_q.assign(out, 100);
  w.bias.assign(out, 0.5f);
  return w;
}

LinearInt8Spec spec_of(const LayerWeights& w, Mode mode) {
  LinearInt8Spec spec;
  spec.in_features = w.in;
  spec.out_features = w.out;
  spec.weights = w.weights.data();
  spec.weight_scales = w.scales.data();
  if (mode == Mode::kStaticInt8) {
    spec.input = InputQuantization::kStaticPerTensor;
    spec.input_scale = 0.05f;
    spec.input_zero_point = 3;
    spec.bias_q = w.bias_q.data();
    spec.output = OutputType::kInt8;
    spec.output_scale = 0.5f;
  } else {
    spec.bias = w.bias.data();
  }
  return spec;
}

struct Buffers {
  std::vector<std::int8_t> x;
  std::vector<float> row_scales;
  std::vector<std::int8_t> y8;
  std::vector<float> y;
  Buffers(int in, int out, int rows)
      : x(static_cast<std::size_t>(in) * rows + kInt8InputPaddingBytes, 7),
        row_scales(rows, 0.02f),
        y8(static_cast<std::size_t>(out) * rows),
        y(static_cast<std::size_t>(out) * rows) {}
};

Status run_once(const LinearInt8& op, Mode mode, Buffers& b, int rows, platform::ThreadPool* pool) {
  return mode == Mode::kStaticInt8
             ? op.run(b.x.data(), rows, b.y8.data(), pool)
             : op.run(b.x.data(), b.row_scales.data(), rows, b.y.data(), pool);
}

// Figures from this case's own timing of its loop (wall clock), as plain counters.
void set_counters(benchmark::State& state, std::int64_t elapsed_ns, double weight_bytes,
                  double macs, double products, std::uint64_t dispatches, int threads) {
  const double seconds = static_cast<double>(elapsed_ns) * 1e-9;
  const double done = static_cast<double>(state.iterations()) * products;
  const double bytes_per_second = done * weight_bytes / products / seconds;
  state.counters["ms_per_product"] = seconds * 1e3 / done;
  state.counters["weight_GBps"] = bytes_per_second * 1e-9;
  state.counters["bw_fraction"] = bytes_per_second / g_read_bandwidth[threads];
  state.counters["int8_GOPS"] = done * 2.0 * macs / products / seconds * 1e-9;
  state.counters["dispatches_per_product"] = static_cast<double>(dispatches) / done;
}

void bm_linear(benchmark::State& state, int in, int out, int rows, int threads, Int8Backend backend,
               Mode mode) {
  const LayerWeights w = make_weights(in, out, 1);
  auto op = LinearInt8::create(spec_of(w, mode), backend);
  if (!op.ok()) {
    state.SkipWithError(op.status().message());
    return;
  }
  platform::ThreadPool pool(threads);
  Buffers b(in, out, rows);
  const std::uint64_t before = pool.dispatch_count();
  const std::int64_t start = platform::monotonic_ns();
  for (auto _ : state) {
    if (!run_once(*op, mode, b, rows, &pool).is_ok()) state.SkipWithError("run failed");
    benchmark::ClobberMemory();
  }
  set_counters(state, platform::monotonic_ns() - start, static_cast<double>(in) * out,
               static_cast<double>(in) * out * rows, 1.0, pool.dispatch_count() - before, threads);
}

// 128 layers of 1 MiB (alternating 512->2048 and 2048->512, an MLP's shapes): 128 MiB.
constexpr int kSequenceLayers = 128;

struct LayerSequence {
  std::vector<LayerWeights> weights;
  std::map<std::pair<int, int>, std::vector<LinearInt8>> ops;  // (backend, mode) -> ops
};

LayerSequence& sequence() {
  static LayerSequence* s = [] {
    auto* seq = new LayerSequence;
    for (int l = 0; l < kSequenceLayers; ++l) {
      seq->weights.push_back(l % 2 ? make_weights(2048, 512, l) : make_weights(512, 2048, l));
    }
    return seq;
  }();
  return *s;
}

// The operators of the sequence for one backend and mode, made on first use; null (and the
// state told why) when the backend cannot make them.
const std::vector<LinearInt8>* sequence_ops(benchmark::State& state, Int8Backend backend,
                                            Mode mode) {
  LayerSequence& seq = sequence();
  auto& ops = seq.ops[{static_cast<int>(backend), static_cast<int>(mode)}];
  if (ops.empty()) {
    for (const LayerWeights& w : seq.weights) {
      auto op = LinearInt8::create(spec_of(w, mode), backend);
      if (!op.ok()) {
        state.SkipWithError(op.status().message());
        ops.clear();
        return nullptr;
      }
      ops.push_back(std::move(op).value());
    }
  }
  return &ops;
}

void bm_layer_sequence(benchmark::State& state, int threads, Int8Backend backend, Mode mode) {
  const std::vector<LinearInt8>* sequence_of = sequence_ops(state, backend, mode);
  if (sequence_of == nullptr) return;
  const std::vector<LinearInt8>& ops = *sequence_of;
  platform::ThreadPool pool(threads);
  Buffers b(2048, 2048, 1);
  const std::uint64_t before = pool.dispatch_count();
  const std::int64_t start = platform::monotonic_ns();
  for (auto _ : state) {
    for (const LinearInt8& op : ops) {
      if (!run_once(op, mode, b, 1, &pool).is_ok()) state.SkipWithError("run failed");
    }
    benchmark::ClobberMemory();
  }
  const double bytes = static_cast<double>(kSequenceLayers) * 512 * 2048;
  set_counters(state, platform::monotonic_ns() - start, bytes, bytes, kSequenceLayers,
               pool.dispatch_count() - before, threads);
}

// The comparison that matters, robust to a shared, noisy machine: each iteration reads
// the 512 MiB probe once and runs the 128-layer sequence once per variant (order rotated),
// all on the same pool, so every figure comes from the same stretch of time.
void bm_sequence_interleaved(benchmark::State& state, int threads) {
  const Int8Backend own = choose_linear_backend(LinearInt8Spec{});
  struct Variant {
    const char* name;
    Int8Backend backend;
    Mode mode;
    const std::vector<LinearInt8>* ops = nullptr;
    double seconds = 0.0;
    std::uint64_t dispatches = 0;
  };
  // avx2: the fallback for x86 CPUs without VNNI, measured here beside the best.
  Variant variants[] = {{"xnnpack_static_i8", Int8Backend::kXnnpack, Mode::kStaticInt8},
                        {"own_static_i8", own, Mode::kStaticInt8},
                        {"own_dynamic_f32", own, Mode::kDynamicFp32},
                        {"avx2_static_i8", Int8Backend::kAvx2, Mode::kStaticInt8}};
  constexpr std::size_t kVariants = sizeof(variants) / sizeof(variants[0]);
  for (Variant& v : variants) {
    v.ops = sequence_ops(state, v.backend, v.mode);
    if (v.ops == nullptr) return;
  }
  platform::ThreadPool pool(threads);
  Buffers b(2048, 2048, 1);
  double probe_seconds = 0.0;
  std::size_t round = 0;
  for (auto _ : state) {
    probe_seconds += read_pass_seconds(g_probe, kProbeBytes, pool);
    for (std::size_t k = 0; k < kVariants; ++k) {
      Variant& v = variants[(round + k) % kVariants];
      const std::uint64_t before = pool.dispatch_count();
      const std::int64_t start = platform::monotonic_ns();
      for (const LinearInt8& op : *v.ops) {
        if (!run_once(op, v.mode, b, 1, &pool).is_ok()) state.SkipWithError("run failed");
      }
      v.seconds += static_cast<double>(platform::monotonic_ns() - start) * 1e-9;
      v.dispatches += pool.dispatch_count() - before;
    }
    ++round;
  }
  const double iterations = static_cast<double>(state.iterations());
  const double read_bps = iterations * static_cast<double>(kProbeBytes) / probe_seconds;
  const double bytes = static_cast<double>(kSequenceLayers) * 512 * 2048;
  state.counters["read_GBps"] = read_bps * 1e-9;
  for (const Variant& v : variants) {
    const double bps = iterations * bytes / v.seconds;
    const std::string name = v.name;
    state.counters[name + "_GBps"] = bps * 1e-9;
    state.counters[name + "_bw_fraction"] = bps / read_bps;
    state.counters[name + "_ms_per_product"] = v.seconds * 1e3 / (iterations * kSequenceLayers);
    state.counters[name + "_dispatches_per_product"] =
        static_cast<double>(v.dispatches) / (iterations * kSequenceLayers);
  }
}

// GELU over one MLP activation of the GPT (4 x 1024): libm erff against the SIMD kernel.
void bm_gelu(benchmark::State& state, bool reference_only) {
  std::vector<float> x(4096), y(4096);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(i % 97) * 0.1f - 4.8f;
  for (auto _ : state) {
    if (reference_only) {
      reference::gelu(x.data(), 4096, GeluApproximation::kErf, y.data());
    } else if (!gelu(x.data(), 4096, GeluApproximation::kErf, y.data()).is_ok()) {
      state.SkipWithError("gelu failed");
    }
    benchmark::ClobberMemory();
  }
}

// One attention step of the GPT at its longest context: 16 heads x 64, 129 positions.
void bm_attention_step(benchmark::State& state, bool reference_only) {
  const AttentionStepShape shape{16, 64, 129, 129};
  std::vector<float> q(16 * 64, 0.1f), k(16 * 129 * 64), v(k.size()), scores(129), out(q.size());
  for (std::size_t i = 0; i < k.size(); ++i) {
    k[i] = static_cast<float>(i % 13) * 0.01f;
    v[i] = static_cast<float>(i % 7) * 0.1f;
  }
  for (auto _ : state) {
    if (reference_only) {
      reference::attention_step(shape, q.data(), k.data(), v.data(), scores.data(), out.data());
    } else if (!attention_step(shape, q.data(), k.data(), v.data(), scores.data(), out.data())
                    .is_ok()) {
      state.SkipWithError("attention_step failed");
    }
    benchmark::ClobberMemory();
  }
}

// Softmax over the three branches' logits of one token (3 x 513).
void bm_softmax(benchmark::State& state, bool reference_only) {
  std::vector<float> x(3 * 513), y(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(i % 31) * 0.3f - 4.0f;
  for (auto _ : state) {
    if (reference_only) {
      reference::softmax(x.data(), 3, 513, y.data());
    } else if (!softmax(x.data(), 3, 513, y.data()).is_ok()) {
      state.SkipWithError("softmax failed");
    }
    benchmark::ClobberMemory();
  }
}

// What one thread-pool dispatch costs by itself (an empty body on every thread): the floor
// under every 1-row product, and on a shared machine the part that grows with its load.
void bm_empty_dispatch(benchmark::State& state, int threads) {
  platform::ThreadPool pool(threads);
  std::atomic<std::size_t> sink{0};
  for (auto _ : state) {
    pool.parallel_for_per_thread(static_cast<std::size_t>(threads), 1,
                                 [&](std::size_t begin, std::size_t) { sink.fetch_add(begin); });
  }
  benchmark::DoNotOptimize(sink.load());
}

// Layer norm of one token's residual stream (1024).
void bm_layer_norm(benchmark::State& state, bool reference_only) {
  std::vector<float> x(1024), y(1024), gamma(1024, 1.0f), beta(1024, 0.0f);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(i % 29) * 0.2f - 2.0f;
  for (auto _ : state) {
    if (reference_only) {
      reference::layer_norm(x.data(), 1, 1024, gamma.data(), beta.data(), 1e-5f, y.data());
    } else if (!layer_norm(x.data(), 1, 1024, gamma.data(), beta.data(), 1e-5f, y.data()).is_ok()) {
      state.SkipWithError("layer_norm failed");
    }
    benchmark::ClobberMemory();
  }
}

void bm_read_bandwidth(benchmark::State& state, int threads) {
  for (auto _ : state) state.SetIterationTime(0.0);
  state.counters["read_GBps"] = g_read_bandwidth[threads] * 1e-9;
}

const char* mode_name(Mode mode) {
  return mode == Mode::kStaticInt8 ? "static_i8" : "dynamic_f32";
}

void register_all() {
  const Int8Backend own = choose_linear_backend(LinearInt8Spec{});
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(("ReadBandwidth/threads:" + std::to_string(threads)).c_str(),
                                 bm_read_bandwidth, threads)
        ->Iterations(1)
        ->UseManualTime();
  }
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(("EmptyDispatch/threads:" + std::to_string(threads)).c_str(),
                                 bm_empty_dispatch, threads)
        ->UseRealTime()
        ->Unit(benchmark::kMicrosecond);
  }
  benchmark::RegisterBenchmark("Gelu4096/reference_erff", bm_gelu, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Gelu4096/dispatched", bm_gelu, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("LayerNorm1024/reference", bm_layer_norm, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("LayerNorm1024/dispatched", bm_layer_norm, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Softmax3x513/reference", bm_softmax, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Softmax3x513/dispatched", bm_softmax, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("AttentionStep16x64x129/reference", bm_attention_step, true)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("AttentionStep16x64x129/dispatched", bm_attention_step, false)
      ->Unit(benchmark::kMicrosecond);
  struct Shape {
    int in, out;
  };
  for (Shape shape : {Shape{512, 2048}, Shape{2048, 512}}) {
    for (int rows : {1, 64}) {
      for (int threads : {1, 2}) {
        struct Variant {
          Int8Backend backend;
          Mode mode;
        };
        for (Variant v : {Variant{Int8Backend::kXnnpack, Mode::kStaticInt8},
                          Variant{own, Mode::kStaticInt8}, Variant{own, Mode::kDynamicFp32}}) {
          const std::string name = std::string("Linear/") + int8_backend_name(v.backend) + "/" +
                                   mode_name(v.mode) + "/" + std::to_string(shape.in) + "x" +
                                   std::to_string(shape.out) + "/rows:" + std::to_string(rows) +
                                   "/threads:" + std::to_string(threads);
          benchmark::RegisterBenchmark(name.c_str(), bm_linear, shape.in, shape.out, rows, threads,
                                       v.backend, v.mode)
              ->UseRealTime()
              ->Unit(benchmark::kMicrosecond);
        }
      }
    }
  }
  for (int threads : {1, 2}) {
    for (auto [backend, mode] :
         {std::pair{Int8Backend::kXnnpack, Mode::kStaticInt8}, std::pair{own, Mode::kStaticInt8},
          std::pair{own, Mode::kDynamicFp32}}) {
      const std::string name = std::string("LayerSequence128MiB/") + int8_backend_name(backend) +
                               "/" + mode_name(mode) + "/rows:1/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), bm_layer_sequence, threads, backend, mode)
          ->UseRealTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  for (int threads : {1, 2}) {
    benchmark::RegisterBenchmark(
        ("SequenceInterleaved128MiB/rows:1/threads:" + std::to_string(threads)).c_str(),
        bm_sequence_interleaved, threads)
        ->UseRealTime()
        ->Unit(benchmark::kMillisecond)
        ->MinTime(2.0);
  }
}

}  // namespace
}  // namespace t2mx::kernels::bench

int main(int argc, char** argv) {
  using namespace t2mx::kernels;
  benchmark::Initialize(&argc, argv);
  if (!cpu_features().avx2) {
    std::fprintf(stderr, "kernels_benchmark: the bandwidth probe needs AVX2\n");
    return 1;
  }
  // Read bandwidth first, in this process, over 512 MiB (beyond any cache).
  using bench::kProbeBytes;
  auto* probe = static_cast<std::uint8_t*>(std::aligned_alloc(64, kProbeBytes));
  if (probe == nullptr) return 1;
  for (std::size_t i = 0; i < kProbeBytes; i += 4096) probe[i] = static_cast<std::uint8_t>(i >> 12);
  for (std::size_t i = 0; i < kProbeBytes; ++i) probe[i] = static_cast<std::uint8_t>(i);
  for (int threads : {1, 2}) {
    t2mx::platform::ThreadPool pool(threads);
    bench::g_read_bandwidth[threads] = bench::measure_read_bandwidth(probe, kProbeBytes, pool, 5);
    std::fprintf(stderr, "read bandwidth, %d thread(s): %.1f GB/s\n", threads,
                 bench::g_read_bandwidth[threads] * 1e-9);
  }
  bench::g_probe = probe;  // kept for the interleaved case; freed at exit
  std::fprintf(stderr, "own int8 backend: %s\n",
               int8_backend_name(choose_linear_backend(LinearInt8Spec{})));
  bench::register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::free(probe);
  return 0;
}
