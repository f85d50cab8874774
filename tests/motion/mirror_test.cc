// Mirroring: the joint map swaps every left joint with its right twin, mirroring twice is the
// identity bit for bit, and on a symmetric skeleton the mirrored motion's joints are the
// original's reflected across the YZ plane.
#include "runtime/motion/mirror.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

TEST(Mirror, JointMapSwapsLeftAndRightNamesAndIsAnInvolution) {
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = mirror_joint(j);
    EXPECT_EQ(mirror_joint(m), j);
    std::string name = kSmplxJointNames[j];
    std::string expected = name;
    if (name.rfind("left_", 0) == 0) expected = "right_" + name.substr(5);
    if (name.rfind("right_", 0) == 0) expected = "left_" + name.substr(6);
    EXPECT_EQ(kSmplxJointNames[m], expected) << name;
  }
}

TEST(Mirror, MirroringTwiceIsTheIdentity) {
  SmplxSequence seq = testing::make_motion({}, 20, 30.0f, 17);
  seq.betas = {0.1f, -0.2f, 0.3f};
  SmplxSequence once, twice;
  ASSERT_TRUE(mirror_sequence(seq.view(), &once).is_ok());
  ASSERT_TRUE(mirror_sequence(once.view(), &twice).is_ok());
  ASSERT_EQ(twice.frames.size(), seq.frames.size());
  EXPECT_EQ(twice.betas, seq.betas);
  for (size_t t = 0; t < seq.frames.size(); ++t) {
    EXPECT_EQ(std::memcmp(&twice.frames[t], &seq.frames[t], sizeof(SmplxFrame)), 0) << t;
  }
  // And once is not the identity.
  EXPECT_NE(std::memcmp(&once.frames[3], &seq.frames[3], sizeof(SmplxFrame)), 0);
}

TEST(Mirror, MirroredJointsAreTheOriginalsReflectedOnASymmetricSkeleton) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 8, 30.0f, 19);
  SmplxSequence mirrored;
  ASSERT_TRUE(mirror_sequence(seq.view(), &mirrored).is_ok());
  for (size_t t = 0; t < seq.frames.size(); ++t) {
    float p[kNumJoints][3], q[kNumJoints][3], l[kNumJoints][9];
    testing::pose_positions(skeleton, seq.frames[t], p, l);
    testing::pose_positions(skeleton, mirrored.frames[t], q, l);
    for (int j = 0; j < kNumJoints; ++j) {
      const int m = mirror_joint(j);
      EXPECT_NEAR(q[j][0], -p[m][0], 1e-5f) << j;
      EXPECT_NEAR(q[j][1], p[m][1], 1e-5f) << j;
      EXPECT_NEAR(q[j][2], p[m][2], 1e-5f) << j;
    }
  }
}

TEST(Mirror, InvalidSequenceIsRejected) {
  SmplxSequence seq = testing::make_motion({}, 2, 30.0f, 1);
  seq.num_expression = 101;
  SmplxSequence out;
  const Status s = mirror_sequence(seq.view(), &out);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("num_expression"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace t2mx::motion
