// The generator on the stand-in rig (assets/standin.t2mxrig, what `t2mx-train data synth` poses
// on by default): its rest skeleton is the design skeleton the generator ships within a few
// centimetres, and motion posed on it keeps its feet on the floor and its joints in limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "runtime/rig/rig.h"
#include "tests/synth/synth_test_support.h"
#include "training/data/synth/joint_limits.h"
#include "training/data/synth/motion_renderer.h"
#include "training/data/synth/standin_skeleton.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

motion::Skeleton rig_skeleton() {
  const char* root = std::getenv("T2MX_SOURCE_DIR");
  const std::string path = std::string(root != nullptr ? root : ".") + "/assets/standin.t2mxrig";
  Result<rig::Rig> rig = rig::Rig::open(path.c_str());
  EXPECT_TRUE(rig.ok()) << path << ": " << rig.status().message();
  return rig.ok() ? rig->rest_skeleton() : standin_design_skeleton();
}

TEST(SynthStandinRig, RestSkeletonMatchesTheDesignSkeleton) {
  const motion::Skeleton rig = rig_skeleton();
  const motion::Skeleton design = standin_design_skeleton();
  for (int j = 0; j < motion::kNumJoints; ++j) {
    float d2 = 0.0f;
    for (int k = 0; k < 3; ++k) {
      const float d = rig.rest_joints[j][k] - design.rest_joints[j][k];
      d2 += d * d;
    }
    EXPECT_LT(std::sqrt(d2), 0.03f) << motion::kSmplxJointNames[j];
  }
}

TEST(SynthStandinRig, MotionPosedOnTheRigStaysOnTheFloorAndInLimits) {
  SynthOptions options;
  options.seed = 3;
  options.skeleton = rig_skeleton();
  options.subsets = {SynthSubset::kBodyHighQuality, SynthSubset::kBodyHandHighQuality};
  const float contact = floor_contact_height(options.skeleton);
  for (const SynthSample& s : generate_samples(options, 0, testing::scaled_count(300), 2)) {
    for (std::size_t f = 0; f < s.sequence.frames.size(); ++f) {
      ASSERT_LT(first_joint_outside_limits(s.sequence.frames[f], 1e-4f, nullptr), 0) << s.id;
      if (s.airborne[f]) continue;
      float p[motion::kNumJoints][3];
      testing::frame_positions(options.skeleton, s.sequence.frames[f], p);
      float lowest = p[kFootJoints[0]][1];
      for (int j : kFootJoints) lowest = std::min(lowest, p[j][1]);
      ASSERT_NEAR(lowest, contact, 0.01f) << s.id << " frame " << f;
    }
  }
}

}  // namespace
}  // namespace t2mx::synth
