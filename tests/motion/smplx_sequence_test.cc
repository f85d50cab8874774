// The SMPL-X sequence type: full-pose layout in SMPL-X's order, validation messages that name
// the field, and frame-rate conversion with slerp.
#include "runtime/motion/smplx_sequence.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runtime/motion/resample.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

TEST(SmplxSequence, FullPoseFollowsSmplxOrderAndRoundTrips) {
  SmplxFrame f;
  f.global_orient[0] = 1.0f;
  f.body_pose[0][1] = 2.0f;   // left hip
  f.body_pose[20][2] = 3.0f;  // right wrist (joint 21)
  f.jaw_pose[0] = 4.0f;
  f.left_eye_pose[1] = 5.0f;
  f.right_eye_pose[2] = 6.0f;
  f.left_hand_pose[0][0] = 7.0f;
  f.right_hand_pose[14][1] = 8.0f;
  f.translation[0] = 9.0f;
  float pose[kNumJoints][3];
  frame_to_full_pose(f, pose);
  EXPECT_EQ(pose[0][0], 1.0f);
  EXPECT_EQ(pose[1][1], 2.0f);
  EXPECT_EQ(pose[21][2], 3.0f);
  EXPECT_EQ(pose[22][0], 4.0f);
  EXPECT_EQ(pose[23][1], 5.0f);
  EXPECT_EQ(pose[24][2], 6.0f);
  EXPECT_EQ(pose[25][0], 7.0f);
  EXPECT_EQ(pose[54][1], 8.0f);
  SmplxFrame back;
  back.translation[0] = -1.0f;
  full_pose_to_frame(pose, &back);
  EXPECT_EQ(back.right_hand_pose[14][1], 8.0f);
  EXPECT_EQ(back.left_eye_pose[1], 5.0f);
  EXPECT_EQ(back.translation[0], -1.0f);  // not part of the full pose: untouched
}

TEST(SmplxSequence, ValidationNamesTheFieldAtFault) {
  SmplxSequence seq = testing::make_motion({}, 5, 30.0f, 2);
  EXPECT_TRUE(validate_sequence(seq.view()).is_ok());
  seq.fps = 0.0f;
  EXPECT_NE(std::string(validate_sequence(seq.view()).message()).find("fps"), std::string::npos);
  seq.fps = 30.0f;
  seq.betas.assign(301, 0.0f);
  EXPECT_NE(std::string(validate_sequence(seq.view()).message()).find("num_betas"),
            std::string::npos);
  seq.betas.assign(10, 0.0f);
  seq.frames[3].body_pose[4][1] = NAN;
  const Status s = validate_sequence(seq.view());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("frames[3]"), std::string::npos) << s.message();
}

// Found by adversarial testing: `t2mx export M.npy --fps 1e9` and an npz with fps 1e-45 asked
// for billions (or, through an int overflow, a negative number) of frames and aborted.
TEST(Resample, TargetRateOutsideTheLimitsIsRefusedBeforeAllocating) {
  const SmplxSequence seq = testing::make_motion({}, 11, 30.0f, 4);
  SmplxSequence out;
  for (float target : {1e9f, 0.5f, 1e-45f, 1001.0f}) {
    const Status s = resample_sequence(seq.view(), target, &out);
    EXPECT_EQ(s.code(), StatusCode::kInvalidArgument) << target;
    EXPECT_NE(std::string(s.message()).find("target_fps is"), std::string::npos) << s.message();
    EXPECT_TRUE(out.frames.empty());
  }
}

TEST(Resample, SourceRateOutsideTheLimitsIsRefused) {
  SmplxSequence seq = testing::make_motion({}, 2, 30.0f, 4);
  seq.fps = 1e-45f;
  SmplxSequence out;
  const Status s = resample_sequence(seq.view(), 30.0f, &out);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message())
                .find("sequence.fps is 1.4013e-45, expected a frame rate in "
                      "[1, 1000]"),
            std::string::npos)
      << s.message();
}

TEST(Resample, ResultLongerThanTheFrameLimitIsRefused) {
  // 300 frames at 1 fps to 1000 fps: 299,001 frames, past kMaxFrames (262,144).
  const SmplxSequence seq = testing::make_motion({}, 300, 1.0f, 4);
  SmplxSequence out;
  const Status s = resample_sequence(seq.view(), 1000.0f, &out);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("would become 299001 frames"), std::string::npos)
      << s.message();
  EXPECT_EQ(resampled_frame_count(2, 1e-45f, 30.0f), std::floor(30.0 / double(1e-45f)) + 1);
}

TEST(Resample, HalvingTheRateKeepsEveryOtherFrame) {
  const SmplxSequence seq = testing::make_motion({}, 11, 60.0f, 4);
  SmplxSequence out;
  ASSERT_TRUE(resample_sequence(seq.view(), 30.0f, &out).is_ok());
  ASSERT_EQ(out.frames.size(), 6u);
  EXPECT_EQ(out.fps, 30.0f);
  for (size_t k = 0; k < out.frames.size(); ++k) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(out.frames[k].translation[i], seq.frames[2 * k].translation[i], 1e-6f);
      EXPECT_NEAR(out.frames[k].body_pose[3][i], seq.frames[2 * k].body_pose[3][i], 1e-5f);
    }
  }
}

TEST(Resample, TwentyToThirtyFpsSlerpsBetweenSourceFrames) {
  const testing::MotionRecipe recipe;
  const SmplxSequence seq = testing::make_motion(recipe, 21, 20.0f, 6);
  SmplxSequence out;
  ASSERT_TRUE(resample_sequence(seq.view(), 30.0f, &out).is_ok());
  ASSERT_EQ(out.frames.size(), 31u);  // 1 s at 30 fps, both ends included
  // Frame 1 at 30 fps is 2/3 of the way from source frame 0 to 1.
  for (int j = 0; j < kNumBodyJoints; ++j) {
    float expected[3];
    slerp_axis_angle(seq.frames[0].body_pose[j], seq.frames[1].body_pose[j], 2.0f / 3.0f, expected);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.frames[1].body_pose[j][i], expected[i], 1e-5f);
  }
  // And it stays close to the motion sampled at that time (the fixture is smooth).
  const SmplxFrame truth = testing::motion_frame_at(recipe, 1.0f / 30.0f, 6);
  float a[9], b[9];
  axis_angle_to_matrix(truth.body_pose[3], a);
  axis_angle_to_matrix(out.frames[1].body_pose[3], b);
  EXPECT_LT(rotation_angle_between(a, b), 0.01f);
}

}  // namespace
}  // namespace t2mx::motion
