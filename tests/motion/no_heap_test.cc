// The per-frame paths of the motion component never touch the heap: forward kinematics, the
// streaming MotionAssembler and the feature encoder are run under t2mx_test_support's
// AllocationCounter (every allocation of this thread, malloc family included) and must
// allocate nothing.
#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/motion_assembler.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::motion {
namespace {

using test_support::AllocationCounter;

TEST(NoHeap, CounterSeesAnAllocation) {
  AllocationCounter counter;
  std::vector<int>* v = new std::vector<int>(4);
  const std::size_t seen = counter.allocations();
  delete v;
  EXPECT_GE(seen, 1u);  // the counter works, so zero below means zero
}

TEST(NoHeap, ForwardKinematicsEncoderAndAssemblerDoNotAllocate) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 16, 30.0f, 3);
  const int rows = feature_frame_count(16);
  std::vector<float> body(rows * kBodyFeatureDim), hand(rows * kHandFeatureDim),
      face(rows * kFaceFeatureDim);
  std::vector<SmplxFrame> out(static_cast<size_t>(rows));
  MotionAssembler assembler(skeleton);
  float local[kNumJoints][9], world[kNumJoints][9], positions[kNumJoints][3];
  float pose[kNumJoints][3];
  std::size_t allocations = 1;
  {
    AllocationCounter counter;
    bool ok =
        encode_features(seq.view(), skeleton, {}, body.data(), hand.data(), face.data()).is_ok();
    for (int t = 0; t < rows; ++t) {
      ok = ok && assembler
                     .assemble_frame(&body[t * kBodyFeatureDim], &hand[t * kHandFeatureDim],
                                     &face[t * kFaceFeatureDim], &out[t], local)
                     .is_ok();
      frame_to_full_pose(out[t], pose);
      pose_to_local_rotations(pose, local);
      forward_kinematics(skeleton, local, out[t].translation, world, positions);
    }
    allocations = counter.allocations();
    EXPECT_TRUE(ok);
  }
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace t2mx::motion
