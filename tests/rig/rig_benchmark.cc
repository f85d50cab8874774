// Rig benchmarks (printed, never timed in tests): forward kinematics of the 55 joints, and
// skinning an SMPL-X-sized mesh (10,475 vertices, 55 joints, 4 influences per vertex, 10 betas,
// 50 expression coefficients on a head-sized support) without pose correctives and with them
// stored fp32 dense (SMPL-X's 61 MB), fp16 dense, and fp16 over the vertices each joint skins
// (the locality SMPL-X's correctives have). Synthetic values: the cost depends on the sizes and
// layouts only. Run: build/<dir>/tests/rig/rig_benchmark (one thread, i.e. one core).
// With T2MX_BENCHMARK_RIG=path/to/file.t2mxrig (e.g. a converted SMPLX_NEUTRAL.npz) the same
// frame is also timed on that rig, with and without its pose correctives.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/rotation.h"
#include "runtime/rig/rig.h"
#include "runtime/rig/rig_builder.h"
#include "runtime/rig/rig_driver.h"
#include "runtime/rig/skinning_kernels.h"

namespace t2mx::rig {
namespace {

constexpr std::uint32_t kVertices = 10475;
constexpr int kJoints = motion::kNumJoints;

enum class Correctives { kNone, kDenseFp32, kDenseFp16, kLocalFp16 };

struct AlignedBuffer {
  explicit AlignedBuffer(std::size_t bytes)
      : data(static_cast<std::uint8_t*>(std::aligned_alloc(64, (bytes + 63) / 64 * 64))) {}
  ~AlignedBuffer() { std::free(data); }
  std::uint8_t* data;
};

RigSource smplx_sized_source(Correctives correctives) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_real_distribution<float> positive(0.1f, 1.0f);
  std::uniform_int_distribution<int> any_joint(0, kJoints - 1);
  std::uniform_int_distribution<std::uint32_t> any_vertex(0, kVertices - 1);
  RigSource source;
  source.name = "benchmark";
  source.num_vertices = kVertices;
  for (std::uint32_t i = 0; i < kVertices * 3; ++i) source.template_vertices.push_back(unit(rng));
  source.shape.num_components = 10;
  for (std::uint32_t i = 0; i < 10 * kVertices * 3; ++i) {
    source.shape.deltas.push_back(0.01f * unit(rng));
  }
  source.expression.num_components = 50;
  for (std::uint32_t v = 0; v < kVertices; v += 3) source.expression.vertices.push_back(v);
  for (std::size_t i = 0; i < 50 * source.expression.vertices.size() * 3; ++i) {
    source.expression.deltas.push_back(0.005f * unit(rng));
  }
  source.joint_regressor.row_offsets.push_back(0);
  for (int j = 0; j < kJoints; ++j) {
    for (int n = 0; n < 8; ++n) {
      source.joint_regressor.columns.push_back(static_cast<std::uint32_t>(j * 190 + n));
      source.joint_regressor.values.push_back(1.0f / 8);
    }
    source.joint_regressor.row_offsets.push_back(source.joint_regressor.columns.size());
  }
  // Four influences per vertex: a joint and three others near it in index order.
  std::vector<std::vector<std::uint32_t>> skinned(kJoints);
  source.skin_weights.row_offsets.push_back(0);
  for (std::uint32_t v = 0; v < kVertices; ++v) {
    const int first = static_cast<int>(v * (kJoints - 4) / kVertices);
    for (int k = 0; k < 4; ++k) {
      source.skin_weights.columns.push_back(first + k);
      source.skin_weights.values.push_back(0.25f);
      skinned[first + k].push_back(v);
    }
    source.skin_weights.row_offsets.push_back(source.skin_weights.columns.size());
  }
  if (correctives != Correctives::kNone) {
    for (int j = 1; j < kJoints; ++j) {
      JointCorrectiveSource joint;
      joint.joint = j;
      if (correctives == Correctives::kLocalFp16) {
        joint.vertices = skinned[j];
        if (joint.vertices.empty()) continue;
      } else {
        for (std::uint32_t v = 0; v < kVertices; ++v) joint.vertices.push_back(v);
      }
      for (std::size_t i = 0; i < joint.vertices.size() * kCorrectiveValuesPerVertex; ++i) {
        joint.values.push_back(0.01f * unit(rng));
      }
      source.correctives.push_back(std::move(joint));
    }
    source.correctives_fp16 = correctives != Correctives::kDenseFp32;
  }
  return source;
}

struct Fixture {
  std::vector<std::uint8_t> file;
  std::unique_ptr<AlignedBuffer> bytes;
  std::unique_ptr<Rig> rig;
  std::unique_ptr<AlignedBuffer> workspace;
  std::unique_ptr<RigDriver> driver;
  std::vector<float> vertices;
  std::vector<float> pose;
  std::vector<float> expression;
  std::size_t corrective_bytes = 0;
  std::uint32_t num_expression = 50;

  Fixture(Correctives correctives, bool skin) {
    const RigSource source = smplx_sized_source(correctives);
    file = build_rig_file(source);
    bytes = std::make_unique<AlignedBuffer>(file.size());
    std::copy(file.begin(), file.end(), bytes->data);
    Result<Rig> loaded = Rig::from_bytes(bytes->data, file.size());
    if (!loaded.ok()) std::abort();
    bind(std::move(loaded).value(), skin, true);
  }

  // A rig file from disk (T2MX_BENCHMARK_RIG).
  Fixture(const char* path, bool use_correctives) {
    Result<Rig> loaded = Rig::open(path);
    if (!loaded.ok()) {
      std::fprintf(stderr, "rig_benchmark: %s\n", loaded.status().message());
      std::abort();
    }
    bind(std::move(loaded).value(), true, use_correctives);
  }

  void bind(Rig loaded, bool skin, bool use_correctives) {
    rig = std::make_unique<Rig>(std::move(loaded));
    if (use_correctives) {
      for (int n = 0; n < rig->num_joint_correctives(); ++n) {
        corrective_bytes += corrective_value_count(rig->joint_corrective(n).num_vertices) *
                            (rig->correctives_are_fp16() ? 2 : 4);
      }
    }
    RigDriverOptions options;
    options.skin_vertices = skin;
    options.pose_correctives = use_correctives;
    const std::size_t size = RigDriver::workspace_bytes(*rig, options);
    workspace = std::make_unique<AlignedBuffer>(size);
    Result<RigDriver> made = RigDriver::create(*rig, options, workspace->data, size);
    if (!made.ok()) std::abort();
    driver = std::make_unique<RigDriver>(std::move(made).value());
    std::vector<float> betas(10, 0.5f);
    if (!driver->set_shape(betas.data(), 10).is_ok()) std::abort();
    num_expression = rig->expression().num_components < 50 ? rig->expression().num_components : 50;
    vertices.resize(RigDriver::vertex_floats(*rig, options));
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> unit(-0.5f, 0.5f);
    for (int i = 0; i < kJoints * 3; ++i) pose.push_back(unit(rng));
    for (int i = 0; i < 50; ++i) expression.push_back(unit(rng));
  }

  void pose_frame() {
    RigFrame frame;
    frame.full_pose = pose.data();
    frame.expression = expression.data();
    frame.num_expression = num_expression;
    RigJoints joints;
    if (!driver->pose(frame, &joints, vertices.data(), vertices.size()).is_ok()) std::abort();
    benchmark::DoNotOptimize(joints.world_positions[54][0]);
    benchmark::ClobberMemory();
  }
};

// FK alone: Rodrigues of 55 axis-angles and the kinematic chain (runtime/motion).
void BM_ForwardKinematics55(benchmark::State& state) {
  Fixture fixture(Correctives::kNone, /*skin=*/false);
  const motion::Skeleton skeleton = fixture.rig->rest_skeleton();
  float local[kJoints][9], world[kJoints][9], positions[kJoints][3];
  const float translation[3] = {0, 0, 0};
  for (auto _ : state) {
    motion::pose_to_local_rotations(reinterpret_cast<const float(*)[3]>(fixture.pose.data()),
                                    local);
    motion::forward_kinematics(skeleton, local, translation, world, positions);
    benchmark::DoNotOptimize(positions[54][0]);
  }
}
BENCHMARK(BM_ForwardKinematics55)->Unit(benchmark::kMicrosecond);

// A joints-only frame of the driver: expression joint offsets (50 x 55 x 3) + FK.
void BM_RigDriverJointsOnly(benchmark::State& state) {
  Fixture fixture(Correctives::kNone, /*skin=*/false);
  for (auto _ : state) fixture.pose_frame();
}
BENCHMARK(BM_RigDriverJointsOnly)->Unit(benchmark::kMicrosecond);

// A skinned frame: joints + expression blend + pose correctives (if any) + LBS.
void BM_RigDriverSkinned(benchmark::State& state) {
  const auto correctives = static_cast<Correctives>(state.range(0));
  static const char* const kLabels[] = {"no pose correctives", "correctives fp32 dense",
                                        "correctives fp16 dense", "correctives fp16 local"};
  Fixture fixture(correctives, /*skin=*/true);
  for (auto _ : state) fixture.pose_frame();
  state.SetLabel(kLabels[state.range(0)]);
  state.counters["corrective_MB"] = static_cast<double>(fixture.corrective_bytes) / 1e6;
  state.counters["corrective_GB/s"] =
      benchmark::Counter(static_cast<double>(fixture.corrective_bytes) * state.iterations(),
                         benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
}
BENCHMARK(BM_RigDriverSkinned)
    ->Arg(static_cast<int>(Correctives::kNone))
    ->Arg(static_cast<int>(Correctives::kDenseFp32))
    ->Arg(static_cast<int>(Correctives::kDenseFp16))
    ->Arg(static_cast<int>(Correctives::kLocalFp16))
    ->Unit(benchmark::kMillisecond);

// The pose-corrective pass alone (all 54 joints of the dense rig into planar offsets), per
// implementation: args = (value type 0 fp32 / 1 fp16, path 0 portable / 1 AVX2+F16C / 2 AVX-512).
void BM_CorrectivePass(benchmark::State& state) {
  const bool fp16 = state.range(0) == 1;
  const auto path = static_cast<CorrectivePath>(state.range(1));
  if (!corrective_path_available(path)) {
    state.SkipWithError("path not available on this CPU");
    return;
  }
  Fixture fixture(fp16 ? Correctives::kDenseFp16 : Correctives::kDenseFp32, /*skin=*/true);
  std::vector<float> offsets(kVertices * 3);
  const float feature[9] = {0.1f, -0.2f, 0.05f, 0.2f, -0.1f, 0.02f, -0.03f, 0.1f, -0.05f};
  for (auto _ : state) {
    std::fill(offsets.begin(), offsets.end(), 0.0f);
    for (int n = 0; n < fixture.rig->num_joint_correctives(); ++n) {
      add_joint_corrective_on(path, fixture.rig->joint_corrective(n), feature, offsets.data(),
                              kVertices);
    }
    benchmark::DoNotOptimize(offsets.data());
    benchmark::ClobberMemory();
  }
  static const char* const kPaths[] = {"portable", "avx2+f16c", "avx512"};
  state.SetLabel(std::string(fp16 ? "fp16 " : "fp32 ") + kPaths[state.range(1)]);
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * fixture.corrective_bytes));
}
BENCHMARK(BM_CorrectivePass)->ArgsProduct({{0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

// Memory bandwidth in the same run, for the corrective GB/s above: a vectorised sum over 64 MB
// (more than any cache), 8 independent accumulators.
void BM_SequentialRead64MB(benchmark::State& state) {
  const std::size_t count = (64u << 20) / sizeof(float);
  AlignedBuffer buffer(count * sizeof(float));
  auto* values = reinterpret_cast<float*>(buffer.data);
  for (std::size_t i = 0; i < count; ++i) values[i] = static_cast<float>(i % 7);
  for (auto _ : state) {
    float sums[64] = {};
    for (std::size_t i = 0; i < count; i += 64) {
      for (int k = 0; k < 64; ++k) sums[k] += values[i + k];
    }
    benchmark::DoNotOptimize(sums);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * count * sizeof(float));
}
BENCHMARK(BM_SequentialRead64MB)->Unit(benchmark::kMillisecond);

// A skinned frame of the rig file named by T2MX_BENCHMARK_RIG.
void BM_RigFileSkinned(benchmark::State& state, const char* path, bool use_correctives) {
  Fixture fixture(path, use_correctives);
  for (auto _ : state) fixture.pose_frame();
  state.SetLabel(use_correctives ? "file, with its pose correctives" : "file, no pose correctives");
  state.counters["vertices"] = fixture.rig->num_vertices();
  state.counters["corrective_MB"] = static_cast<double>(fixture.corrective_bytes) / 1e6;
}

}  // namespace
}  // namespace t2mx::rig

int main(int argc, char** argv) {
  if (const char* path = std::getenv("T2MX_BENCHMARK_RIG")) {
    for (const bool correctives : {false, true}) {
      benchmark::RegisterBenchmark(
          correctives ? "BM_RigFileSkinned/correctives" : "BM_RigFileSkinned/no_correctives",
          t2mx::rig::BM_RigFileSkinned, path, correctives)
          ->Unit(benchmark::kMillisecond);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
