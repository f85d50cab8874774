// How fast the file formats are at SMPL-X sizes: reading an npz of a shapedirs-sized array
// (10475 x 3 x 100 float32, 12.6 MB; stored and deflated), building a .glb of an SMPL-X-sized
// mesh (10475 vertices, 20908 triangles, 50 morph targets) with 300 frames (10 s), and writing
// + reading a 300-frame BVH. Host tools only: these bound `t2mx export` and the rig import.
#include <benchmark/benchmark.h>

#include <random>

#include "runtime/export/bvh.h"
#include "runtime/export/gltf.h"
#include "runtime/export/npz.h"
#include "tests/export/fixtures.h"

namespace t2mx::exporter {
namespace {

std::vector<float> random_floats(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> d(0.0f, 0.01f);
  std::vector<float> v(n);
  for (float& x : v) x = d(rng);
  return v;
}

void BM_ParseNpz(benchmark::State& state) {
  const NpzCompression compression =
      state.range(0) == 0 ? NpzCompression::kStored : NpzCompression::kDeflate;
  NpzArchive archive;
  archive.set("shapedirs", make_float32_array({10475, 3, 100}, random_floats(10475 * 3 * 100, 1)));
  auto bytes = serialize_npz(archive, compression);
  if (!bytes.ok()) {
    state.SkipWithError(bytes.status().message());
    return;
  }
  for (auto _ : state) {
    auto parsed = parse_npz(bytes->data(), bytes->size(), "bench.npz");
    benchmark::DoNotOptimize(parsed.ok());
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * 10475 * 3 * 100 * 4);
  state.counters["file_MB"] = static_cast<double>(bytes->size()) / 1e6;
}
BENCHMARK(BM_ParseNpz)->Arg(0)->Arg(1)->ArgName("deflate")->Unit(benchmark::kMillisecond);

void BM_MakeGlbSmplxSized(benchmark::State& state) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  const int frames = 300;
  ExportAnimation animation = testing::random_animation(skeleton, frames);
  ExportMesh mesh;
  const std::size_t v = 10475;
  mesh.positions = random_floats(v * 3, 2);
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> vertex(0, v - 1);
  for (std::size_t t = 0; t < 20908 * 3; ++t) mesh.indices.push_back(vertex(rng));
  for (std::size_t i = 0; i < v; ++i) {
    mesh.joints.insert(mesh.joints.end(), {static_cast<std::uint16_t>(i % 55), 0, 0, 0});
    mesh.weights.insert(mesh.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  }
  for (int t = 0; t < 50; ++t) {
    mesh.morph_targets.push_back(
        {"e" + std::to_string(t), random_floats(v * 3, 10u + static_cast<unsigned>(t))});
  }
  mesh.morph_weights = random_floats(static_cast<std::size_t>(frames) * 50, 4);
  std::size_t bytes = 0;
  for (auto _ : state) {
    auto glb = make_glb(skeleton, animation, &mesh);
    bytes = glb.ok() ? glb->size() : 0;
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["glb_MB"] = static_cast<double>(bytes) / 1e6;
}
BENCHMARK(BM_MakeGlbSmplxSized)->Unit(benchmark::kMillisecond);

void BM_BvhWriteAndRead300Frames(benchmark::State& state) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  auto motion = make_bvh_motion(skeleton, testing::random_animation(skeleton, 300));
  if (!motion.ok()) {
    state.SkipWithError(motion.status().message());
    return;
  }
  for (auto _ : state) {
    std::string text = serialize_bvh(*motion);
    auto parsed = parse_bvh(text.data(), text.size(), "bench.bvh");
    benchmark::DoNotOptimize(parsed.ok());
  }
}
BENCHMARK(BM_BvhWriteAndRead300Frames)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace t2mx::exporter

BENCHMARK_MAIN();
