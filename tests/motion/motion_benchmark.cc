// Motion benchmarks: forward kinematics of the 55 SMPL-X joints per frame, the per-frame
// feature -> SMPL-X reconstruction (MotionAssembler), and the SMPL-X -> feature encoder.
#include <benchmark/benchmark.h>

#include <vector>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/motion_assembler.h"
#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

constexpr int kFrames = 64;

SmplxSequence bench_motion() {
  return testing::make_motion({}, kFrames + 1, 30.0f, 99);
}

void BM_ForwardKinematics55(benchmark::State& state) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = bench_motion();
  std::vector<float> local(static_cast<size_t>(kFrames) * kNumJoints * 9);
  for (int t = 0; t < kFrames; ++t) {
    float pose[kNumJoints][3];
    frame_to_full_pose(seq.frames[t], pose);
    pose_to_local_rotations(pose, reinterpret_cast<float(*)[9]>(&local[t * kNumJoints * 9]));
  }
  float world[kNumJoints][9], positions[kNumJoints][3];
  int t = 0;
  for (auto _ : state) {
    forward_kinematics(skeleton, reinterpret_cast<const float(*)[9]>(&local[t * kNumJoints * 9]),
                       seq.frames[t].translation, world, positions);
    benchmark::DoNotOptimize(positions);
    benchmark::ClobberMemory();
    t = (t + 1) % kFrames;
  }
  state.SetLabel("per frame, 55 joints, local rotation matrices in");
}
BENCHMARK(BM_ForwardKinematics55);

void BM_AxisAngleToMatricesAndForwardKinematics55(benchmark::State& state) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = bench_motion();
  float pose[kNumJoints][3], local[kNumJoints][9], world[kNumJoints][9], positions[kNumJoints][3];
  int t = 0;
  for (auto _ : state) {
    frame_to_full_pose(seq.frames[t], pose);
    pose_to_local_rotations(pose, local);
    forward_kinematics(skeleton, local, seq.frames[t].translation, world, positions);
    benchmark::DoNotOptimize(positions);
    benchmark::ClobberMemory();
    t = (t + 1) % kFrames;
  }
  state.SetLabel("per frame, SMPL-X axis-angle frame in");
}
BENCHMARK(BM_AxisAngleToMatricesAndForwardKinematics55);

void BM_AssembleFrame(benchmark::State& state) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = bench_motion();
  std::vector<float> body(kFrames * kBodyFeatureDim), hand(kFrames * kHandFeatureDim),
      face(kFrames * kFaceFeatureDim);
  if (!encode_features(seq.view(), skeleton, {}, body.data(), hand.data(), face.data()).is_ok()) {
    state.SkipWithError("encode_features failed");
    return;
  }
  MotionAssembler assembler(skeleton);
  SmplxFrame out;
  int t = 0;
  for (auto _ : state) {
    const Status s = assembler.assemble_frame(
        &body[t * kBodyFeatureDim], &hand[t * kHandFeatureDim], &face[t * kFaceFeatureDim], &out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
    t = (t + 1) % kFrames;
  }
  state.SetLabel("per frame, body+hand+face features -> SMPL-X axis-angle");
}
BENCHMARK(BM_AssembleFrame);

void BM_EncodeFeatures(benchmark::State& state) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = bench_motion();
  std::vector<float> body(kFrames * kBodyFeatureDim), hand(kFrames * kHandFeatureDim),
      face(kFrames * kFaceFeatureDim);
  for (auto _ : state) {
    const Status s =
        encode_features(seq.view(), skeleton, {}, body.data(), hand.data(), face.data());
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(body.data());
  }
  state.SetItemsProcessed(state.iterations() * kFrames);
  state.SetLabel("64 frames per iteration (items = frames)");
}
BENCHMARK(BM_EncodeFeatures);

}  // namespace
}  // namespace t2mx::motion

BENCHMARK_MAIN();
