// The per-frame paths of the motion component never touch the heap: forward kinematics, the
// streaming MotionAssembler and the feature encoder are run with a counting global operator
// new (this test binary replaces it) and must allocate nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/motion_assembler.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  if (g_counting.load()) g_allocations.fetch_add(1);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) std::abort();
  return p;
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace t2mx::motion {
namespace {

// Counts operator new calls made while alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations.store(0);
    g_counting.store(true);
  }
  ~AllocationCounter() { g_counting.store(false); }
  long count() const { return g_allocations.load(); }
};

TEST(NoHeap, CounterSeesAnAllocation) {
  AllocationCounter counter;
  std::vector<int>* v = new std::vector<int>(4);
  const long seen = counter.count();
  delete v;
  EXPECT_GE(seen, 1);  // the counter works, so zero below means zero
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
  long allocations = -1;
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
    allocations = counter.count();
    EXPECT_TRUE(ok);
  }
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace t2mx::motion
