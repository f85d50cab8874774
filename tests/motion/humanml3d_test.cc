// HumanML3D 263: recover_from_ric on a hand-computed case, joint positions -> 263 -> positions
// -> 263 round trips (with and without the released forward smoothing, through +-180 degree
// turns), and the mapping into our 260-dim body feature at 30 fps.
#include "runtime/motion/humanml3d.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/humanml3d_stream.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

TEST(HumanMl3d, RecoverFromRicMatchesAHandComputedCase) {
  // Three frames. Yaw half-steps 0.1 then -0.05; XZ steps (0, 0.5) then (0.2, 0.3); heights
  // 0.9, 0.92, 0.94; joint 1 at (0.1, 0.8, 0) in every heading frame.
  std::vector<float> f(3 * kHumanMl3dDim, 0.0f);
  const float root[3][4] = {
      {0.1f, 0.0f, 0.5f, 0.9f}, {-0.05f, 0.2f, 0.3f, 0.92f}, {0.0f, 0.0f, 0.0f, 0.94f}};
  for (int t = 0; t < 3; ++t) {
    for (int i = 0; i < 4; ++i) f[t * kHumanMl3dDim + i] = root[t][i];
    f[t * kHumanMl3dDim + 4] = 0.1f;
    f[t * kHumanMl3dDim + 5] = 0.8f;
  }
  std::vector<float> p(3 * kHumanMl3dJoints * 3);
  std::vector<float> headings(3);
  ASSERT_TRUE(humanml3d_recover_from_ric(f.data(), 3, p.data(), headings.data()).is_ok());
  auto at = [&](int t, int j, int i) { return p[(t * kHumanMl3dJoints + j) * 3 + i]; };
  // Frame 0: root at the origin, no turn.
  EXPECT_NEAR(at(0, 0, 0), 0.0f, 1e-7f);
  EXPECT_NEAR(at(0, 0, 1), 0.9f, 1e-7f);
  EXPECT_NEAR(at(0, 1, 0), 0.1f, 1e-7f);
  EXPECT_NEAR(at(0, 1, 2), 0.0f, 1e-7f);
  // Frame 1: r_rot angle 0.1 -> heading -0.2 rad; root = Ry(-0.2) (0, 0, 0.5)
  //   = (0.5 sin(-0.2), 0, 0.5 cos(-0.2)) = (-0.09933467, 0.92, 0.49003329);
  // joint 1 = root + Ry(-0.2) (0.1, 0, 0) = root + (0.098006658, 0, 0.019866933).
  EXPECT_NEAR(headings[1], -0.2f, 1e-6f);
  EXPECT_NEAR(at(1, 0, 0), -0.09933467f, 1e-6f);
  EXPECT_NEAR(at(1, 0, 1), 0.92f, 1e-6f);
  EXPECT_NEAR(at(1, 0, 2), 0.49003329f, 1e-6f);
  EXPECT_NEAR(at(1, 1, 0), -0.00132801f, 1e-6f);
  EXPECT_NEAR(at(1, 1, 1), 0.8f, 1e-6f);
  EXPECT_NEAR(at(1, 1, 2), 0.50990022f, 1e-6f);
  // Frame 2: angle 0.05 -> heading -0.1; step Ry(-0.1) (0.2, 0, 0.3) = (0.16905080, 0,
  // 0.31846793), so root = (0.06971613, 0.94, 0.80850122).
  EXPECT_NEAR(headings[2], -0.1f, 1e-6f);
  EXPECT_NEAR(at(2, 0, 0), 0.06971613f, 1e-6f);
  EXPECT_NEAR(at(2, 0, 1), 0.94f, 1e-6f);
  EXPECT_NEAR(at(2, 0, 2), 0.80850122f, 1e-6f);
}

// Joint positions (T x 22 x 3) of a generated motion on the test skeleton.
std::vector<float> joint_positions(const SmplxSequence& seq, const Skeleton& skeleton) {
  std::vector<float> out(seq.frames.size() * kHumanMl3dJoints * 3);
  for (size_t t = 0; t < seq.frames.size(); ++t) {
    float pos[kNumJoints][3], local[kNumJoints][9];
    testing::pose_positions(skeleton, seq.frames[t], pos, local);
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      for (int i = 0; i < 3; ++i) out[(t * kHumanMl3dJoints + j) * 3 + i] = pos[j][i];
    }
  }
  return out;
}

// HumanML3D's canonical placement, computed here independently: floor at the lowest joint, frame
// 0's root at the XZ origin, frame 0 facing +Z by (right - left) hips + shoulders.
std::vector<float> canonical(const std::vector<float>& p, int frames) {
  float floor = INFINITY;
  for (size_t i = 1; i < p.size(); i += 3) floor = std::fmin(floor, p[i]);
  const float* f0 = p.data();
  float across[3];
  for (int i = 0; i < 3; ++i) {
    across[i] = (f0[2 * 3 + i] - f0[1 * 3 + i]) + (f0[17 * 3 + i] - f0[16 * 3 + i]);
  }
  const float yaw = std::atan2(across[2], -across[0]);  // forward = up x across
  float r[9];
  yaw_to_matrix(-yaw, r);
  std::vector<float> out(p.size());
  for (int t = 0; t < frames; ++t) {
    for (int j = 0; j < kHumanMl3dJoints; ++j) {
      const size_t k = (static_cast<size_t>(t) * kHumanMl3dJoints + j) * 3;
      const float d[3] = {p[k] - f0[0], p[k + 1] - floor, p[k + 2] - f0[2]};
      rotate(r, d, &out[k]);
    }
  }
  return out;
}

testing::MotionRecipe turning_walk() {
  testing::MotionRecipe r;
  r.turn_rate = 1.5f;  // the heading sweeps well past +-180 degrees from frame 0
  return r;
}

void check_positions_round_trip(const HumanMl3dOptions& options, int compare_rows) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const int frames = 200;
  const SmplxSequence seq = testing::make_motion(turning_walk(), frames, 20.0f, 21);
  const std::vector<float> positions = joint_positions(seq, skeleton);
  const int rows = humanml3d_feature_frames(frames);
  std::vector<float> features(static_cast<size_t>(rows) * kHumanMl3dDim);
  ASSERT_TRUE(humanml3d_from_positions(positions.data(), frames, options, features.data()).is_ok());

  // 263 -> positions: the canonical motion, frames 0..rows-1.
  std::vector<float> recovered(static_cast<size_t>(rows) * kHumanMl3dJoints * 3);
  std::vector<float> headings(static_cast<size_t>(rows));
  ASSERT_TRUE(
      humanml3d_recover_from_ric(features.data(), rows, recovered.data(), headings.data()).is_ok());
  const std::vector<float> expected = canonical(positions, frames);
  float worst = 0.0f;
  for (size_t i = 0; i < recovered.size(); ++i) {
    worst = std::fmax(worst, std::fabs(recovered[i] - expected[i]));
  }
  EXPECT_LT(worst, 1e-3f);
  // The released arcsin(q_y) would flip the sign of the yaw step where the heading passes 180
  // degrees from frame 0; the fixture must go there for this test to mean anything.
  float farthest = 0.0f;
  for (float h : headings) farthest = std::fmax(farthest, std::fabs(h));
  EXPECT_GT(farthest, 3.3f) << "fixture must turn past 180 degrees";

  // positions -> 263 again: the same features where the smoothing window allows.
  const int rows2 = humanml3d_feature_frames(rows);
  std::vector<float> again(static_cast<size_t>(rows2) * kHumanMl3dDim);
  ASSERT_TRUE(humanml3d_from_positions(recovered.data(), rows, options, again.data()).is_ok());
  float worst_feature = 0.0f;
  for (int t = 0; t < compare_rows; ++t) {
    for (int i = 0; i < kHumanMl3dDim; ++i) {
      const size_t k = static_cast<size_t>(t) * kHumanMl3dDim + i;
      if (i >= kHumanMl3dContactsSegment.offset) {
        EXPECT_EQ(again[k], features[k]) << t;
      } else {
        worst_feature = std::fmax(worst_feature, std::fabs(again[k] - features[k]));
      }
    }
  }
  EXPECT_LT(worst_feature, 1e-3f);
}

TEST(HumanMl3d, PositionsTo263ToPositionsTo263RoundTripsWithoutSmoothing) {
  HumanMl3dOptions options;
  options.smooth_forward = false;
  check_positions_round_trip(options, 198);
}

TEST(HumanMl3d, RoundTripsWithReleasedSmoothingAwayFromTheClipEnd) {
  // The sigma-20 smoothing reaches 80 frames: rows that far from the (shorter) second clip's end
  // see the same window.
  check_positions_round_trip(HumanMl3dOptions{}, 198 - 81);
}

TEST(HumanMl3d, RotationsAreHumanMl3dIkNotSmplxParameters) {
  // The 6D block holds minimal rotations from HumanML3D's raw offsets: for a motion whose SMPL-X
  // knee rotations include a twist, they differ from the SMPL-X local rotations.
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 10, 20.0f, 3);
  const std::vector<float> positions = joint_positions(seq, skeleton);
  std::vector<float> f(9 * kHumanMl3dDim);
  ASSERT_TRUE(humanml3d_from_positions(positions.data(), 10, {}, f.data()).is_ok());
  float r[9];
  rotation_6d_to_matrix(&f[kHumanMl3dRotationsSegment.offset + 6 * (4 - 1)], r);
  float smplx[9];
  axis_angle_to_matrix(seq.frames[0].body_pose[4 - 1], smplx);
  EXPECT_GT(rotation_angle_between(r, smplx), 0.01f);
  // But the positions block rebuilds every joint of frame 0 from the root (HumanML3D's ric).
  std::vector<float> p(9 * kHumanMl3dJoints * 3);
  ASSERT_TRUE(humanml3d_recover_from_ric(f.data(), 9, p.data()).is_ok());
  const std::vector<float> expected = canonical(positions, 10);
  for (int k = 0; k < kHumanMl3dJoints * 3; ++k) EXPECT_NEAR(p[k], expected[k], 1e-4f);
}

TEST(HumanMl3d, MappingTo260At30FpsMatchesDirectEncodingOfTheSameMotion) {
  const Skeleton skeleton = testing::make_test_skeleton();
  testing::MotionRecipe recipe;
  recipe.spine_twist = 0.0f;  // so HumanML3D's shoulder-and-hip heading equals the root's yaw
  recipe.lean = 0.0f;
  const int frames20 = 41;  // 2 s
  const SmplxSequence at20 = testing::make_motion(recipe, frames20, 20.0f, 33);
  const SmplxSequence at30 = testing::make_motion(recipe, 61, 30.0f, 33);
  const std::vector<float> positions = joint_positions(at20, skeleton);
  HumanMl3dOptions options;
  options.smooth_forward = false;
  options.released_face_direction = false;
  std::vector<float> f263(static_cast<size_t>(frames20 - 1) * kHumanMl3dDim);
  ASSERT_TRUE(humanml3d_from_positions(positions.data(), frames20, options, f263.data()).is_ok());
  const int rows = humanml3d_body_frames_at_30fps(frames20 - 1);
  ASSERT_EQ(rows, 58);  // 40 frames at 20 fps span 1.95 s: 59 frames at 30 fps, minus one
  std::vector<float> mapped(static_cast<size_t>(rows) * kBodyFeatureDim);
  ASSERT_TRUE(humanml3d_to_body_features(f263.data(), frames20 - 1, mapped.data()).is_ok());
  std::vector<float> direct(60 * kBodyFeatureDim);
  ASSERT_TRUE(encode_features(at30.view(), skeleton, {}, direct.data(), nullptr, nullptr).is_ok());

  float worst_position = 0.0f, worst_velocity = 0.0f, worst_yaw = 0.0f, worst_root = 0.0f;
  for (int t = 0; t < rows; ++t) {
    const float* a = &mapped[static_cast<size_t>(t) * kBodyFeatureDim];
    const float* b = &direct[static_cast<size_t>(t) * kBodyFeatureDim];
    worst_yaw = std::fmax(worst_yaw, std::fabs(a[kRootYawStep] - b[kRootYawStep]));
    for (int i = 1; i < 4; ++i) worst_root = std::fmax(worst_root, std::fabs(a[i] - b[i]));
    for (int i = 0; i < 63; ++i) {
      const int k = kBodyPositionsSegment.offset + i;
      worst_position = std::fmax(worst_position, std::fabs(a[k] - b[k]));
      const int v = kBodyVelocitiesSegment.offset + i;
      worst_velocity = std::fmax(worst_velocity, std::fabs(a[v] - b[v]));
    }
  }
  std::printf("mapped vs direct: position %.4f m, root %.4f, velocity %.4f m/frame, yaw %.5f\n",
              worst_position, worst_root, worst_velocity, worst_yaw);
  // Linear resampling of 20 fps positions costs millimetres, not more.
  EXPECT_LT(worst_position, 0.015f);
  EXPECT_LT(worst_root, 0.01f);
  // A velocity is the difference of two resampled positions: at most twice their error.
  EXPECT_LT(worst_velocity, 2.0f * worst_position + 1e-4f);
  EXPECT_LT(worst_yaw, 0.003f);
}

TEST(HumanMl3d, BadInputIsRejectedByName) {
  std::vector<float> f(2 * kHumanMl3dDim, 0.0f);
  std::vector<float> p(2 * kHumanMl3dJoints * 3);
  f[kHumanMl3dDim + 7] = NAN;
  const Status s = humanml3d_recover_from_ric(f.data(), 2, p.data());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("features[1][7]"), std::string::npos) << s.message();
  EXPECT_FALSE(humanml3d_from_positions(p.data(), 1, {}, f.data()).is_ok());
}

// Feature frames of a real motion (the 2 s walk of the mapping test above), `frames` of them.
std::vector<float> walk_features(int frames) {
  const Skeleton skeleton = testing::make_test_skeleton();
  testing::MotionRecipe recipe;
  const SmplxSequence at20 = testing::make_motion(recipe, frames + 1, 20.0f, 33);
  const std::vector<float> positions = joint_positions(at20, skeleton);
  std::vector<float> f263(static_cast<size_t>(frames) * kHumanMl3dDim);
  EXPECT_TRUE(humanml3d_from_positions(positions.data(), frames + 1, {}, f263.data()).is_ok());
  return f263;
}

struct Rows {
  std::vector<float> values;
};
void keep_row(void* context, const float* row) {
  auto* rows = static_cast<Rows*>(context);
  rows->values.insert(rows->values.end(), row, row + kBodyFeatureDim);
}

TEST(Humanml3dBodyStream, ReleasesTheWholeSequenceMappingRowByRowAsSoonAsFinal) {
  for (int frames : {2, 3, 4, 5, 17, 40}) {
    const std::vector<float> f263 = walk_features(frames);
    const int rows = humanml3d_body_frames_at_30fps(frames);
    std::vector<float> whole(static_cast<size_t>(rows) * kBodyFeatureDim);
    ASSERT_TRUE(humanml3d_to_body_features(f263.data(), frames, whole.data()).is_ok());

    Humanml3dBodyStream stream;
    Rows out;
    for (int t = 0; t < frames; ++t) {
      const long long before = stream.rows_out();
      ASSERT_TRUE(
          stream.push(&f263[static_cast<size_t>(t) * kHumanMl3dDim], keep_row, &out).is_ok());
      EXPECT_LE(stream.rows_out() - before, Humanml3dBodyStream::kMaxRowsPerPush);
      // Row m is out once source frame floor((m + 1) * 2 / 3) + 1 is in: after t + 1 frames,
      // every row m with (m + 1) * 2 / 3 < t, i.e. m < 3t / 2 - 1, is released.
      EXPECT_GE(stream.rows_out(), std::max(0, (3 * t + 1) / 2 - 1)) << frames << " at " << t;
    }
    const long long before = stream.rows_out();
    stream.finish(keep_row, &out);
    EXPECT_LE(stream.rows_out() - before, Humanml3dBodyStream::kMaxRowsPerFinish);
    ASSERT_EQ(out.values.size(), whole.size()) << frames << " frames";
    EXPECT_EQ(std::memcmp(out.values.data(), whole.data(), whole.size() * sizeof(float)), 0)
        << frames << " frames";
  }
}

TEST(Humanml3dBodyStream, RefusesNonFiniteFramesWithoutConsumingThem) {
  std::vector<float> f263 = walk_features(4);
  Humanml3dBodyStream stream;
  Rows out;
  ASSERT_TRUE(stream.push(f263.data(), keep_row, &out).is_ok());
  f263[kHumanMl3dDim + 70] = NAN;
  const Status bad = stream.push(&f263[kHumanMl3dDim], keep_row, &out);
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(bad.message()).find("frame 1, feature 70"), std::string::npos)
      << bad.message();
  EXPECT_EQ(stream.frames_in(), 1);
  EXPECT_EQ(stream.push(nullptr, keep_row, &out).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::motion
