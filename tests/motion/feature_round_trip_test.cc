// SMPL-X -> T2M-X features -> SMPL-X: the round trip reproduces joint positions (1 mm; on
// these exact features 0.01 mm) and rotations (0.5 degrees; here 0.001 degrees) up to what the
// representation drops by design (initial heading and XZ, floor height, last frame, eyes,
// expression past 50), and the assembler's leg solve does what paper 3.4 asks (legs follow
// positions, upper body follows rotations).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "runtime/motion/body_feature.h"
#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/motion_assembler.h"
#include "runtime/motion/rotation.h"
#include "tests/motion/motion_fixtures.h"

namespace t2mx::motion {
namespace {

constexpr float kDegree = 3.14159265f / 180.0f;

struct Encoded {
  int rows = 0;
  std::vector<float> body, hand, face;
};

Encoded encode(const SmplxSequence& seq, const Skeleton& skeleton,
               FeatureEncoderOptions options = {}) {
  Encoded e;
  e.rows = feature_frame_count(static_cast<int>(seq.frames.size()));
  e.body.resize(static_cast<size_t>(e.rows) * kBodyFeatureDim);
  e.hand.resize(static_cast<size_t>(e.rows) * kHandFeatureDim);
  e.face.resize(static_cast<size_t>(e.rows) * kFaceFeatureDim);
  const Status s =
      encode_features(seq.view(), skeleton, options, e.body.data(), e.hand.data(), e.face.data());
  EXPECT_TRUE(s.is_ok()) << s.message();
  return e;
}

std::vector<SmplxFrame> assemble(const Encoded& e, const Skeleton& skeleton,
                                 AssemblerOptions options = {}) {
  std::vector<SmplxFrame> out(static_cast<size_t>(e.rows));
  const Status s = assemble_sequence(skeleton, options, e.body.data(), e.hand.data(), e.face.data(),
                                     e.rows, out.data());
  EXPECT_TRUE(s.is_ok()) << s.message();
  return out;
}

// The original motion moved the way the features define it: floor at y = 0, frame 0's root at
// the XZ origin, frame 0's heading turned to +Z.
struct Canonicaliser {
  float to_canonical[9];
  float origin[3];

  Canonicaliser(const Skeleton& skeleton, const SmplxSequence& seq) {
    float floor = INFINITY;
    float pos[kNumJoints][3], local[kNumJoints][9];
    for (const SmplxFrame& f : seq.frames) {
      testing::pose_positions(skeleton, f, pos, local);
      for (int j = 0; j < 22; ++j) floor = std::fmin(floor, pos[j][1]);
    }
    testing::pose_positions(skeleton, seq.frames[0], pos, local);
    float root_rotation[9];
    axis_angle_to_matrix(seq.frames[0].global_orient, root_rotation);
    yaw_to_matrix(-heading_yaw(root_rotation), to_canonical);
    origin[0] = pos[0][0];
    origin[1] = floor;
    origin[2] = pos[0][2];
  }
  void position(const float p[3], float out[3]) const {
    const float d[3] = {p[0] - origin[0], p[1] - origin[1], p[2] - origin[2]};
    rotate(to_canonical, d, out);
  }
  void orientation(const float r[9], float out[9]) const { multiply(to_canonical, r, out); }
};

struct RoundTripError {
  float position_m = 0.0f;
  float rotation_rad = 0.0f;
};

RoundTripError round_trip_error(const Skeleton& skeleton, const SmplxSequence& seq,
                                const std::vector<SmplxFrame>& rebuilt) {
  const Canonicaliser canon(skeleton, seq);
  RoundTripError err;
  for (size_t t = 0; t < rebuilt.size(); ++t) {
    float p0[kNumJoints][3], l0[kNumJoints][9], p1[kNumJoints][3], l1[kNumJoints][9];
    testing::pose_positions(skeleton, seq.frames[t], p0, l0);
    testing::pose_positions(skeleton, rebuilt[t], p1, l1);
    for (int j = 0; j < kNumJoints; ++j) {
      float c[3];
      canon.position(p0[j], c);
      for (int i = 0; i < 3; ++i)
        err.position_m = std::fmax(err.position_m, std::fabs(c[i] - p1[j][i]));
    }
    float g[9];
    canon.orientation(l0[0], g);
    err.rotation_rad = std::fmax(err.rotation_rad, rotation_angle_between(g, l1[0]));
    for (int j = 1; j < kNumJoints; ++j) {
      if (j == kLeftEyeJoint || j == kRightEyeJoint) continue;  // not represented
      err.rotation_rad = std::fmax(err.rotation_rad, rotation_angle_between(l0[j], l1[j]));
    }
  }
  return err;
}

struct NamedRecipe {
  const char* name;
  testing::MotionRecipe recipe;
};

std::vector<NamedRecipe> varied_recipes() {
  std::vector<NamedRecipe> r;
  testing::MotionRecipe walk;
  r.push_back({"walk_with_turns", walk});
  testing::MotionRecipe turn_around = walk;
  turn_around.turn_rate = 2.5f;  // sweeps the heading through +-180 degrees
  turn_around.walk_speed = 0.6f;
  r.push_back({"turn_around", turn_around});
  testing::MotionRecipe crouch = walk;
  crouch.crouch = 1.0f;
  crouch.walk_speed = 0.2f;
  r.push_back({"crouch", crouch});
  testing::MotionRecipe arms = walk;
  arms.arm_swing = 1.0f;
  arms.finger_curl = 1.5f;
  arms.lean = 0.3f;
  r.push_back({"arm_swing_finger_curls", arms});
  return r;
}

TEST(FeatureRoundTrip, ReproducesJointPositionsWithin1mmAndRotationsWithinHalfADegree) {
  const Skeleton skeleton = testing::make_test_skeleton();
  for (const NamedRecipe& nr : varied_recipes()) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      const SmplxSequence seq = testing::make_motion(nr.recipe, 90, 30.0f, seed);
      const Encoded e = encode(seq, skeleton);
      ASSERT_EQ(e.rows, 89);
      // The yaw step is wrapped: a turn through +-180 degrees is a small step, not ~pi.
      for (int t = 0; t < e.rows; ++t) {
        ASSERT_LT(std::fabs(e.body[static_cast<size_t>(t) * kBodyFeatureDim + kRootYawStep]), 0.1f)
            << nr.name << " frame " << t;
      }
      const std::vector<SmplxFrame> rebuilt = assemble(e, skeleton);
      const RoundTripError err = round_trip_error(skeleton, seq, rebuilt);
      std::printf("%-24s seed %u: max joint error %.3f mm, max rotation error %.4f deg\n", nr.name,
                  seed, err.position_m * 1000.0f, err.rotation_rad / kDegree);
      EXPECT_LT(err.position_m, 1e-3f) << nr.name << " seed " << seed;
      EXPECT_LT(err.rotation_rad, 0.5f * kDegree) << nr.name << " seed " << seed;
      // On exact features the trip is far tighter (measured <= 0.002 mm and 0.0002 degrees,
      // host and aarch64): the README's "< 0.01 mm, < 0.001 degrees".
      EXPECT_LT(err.position_m, 1e-5f) << nr.name << " seed " << seed;
      EXPECT_LT(err.rotation_rad, 0.001f * kDegree) << nr.name << " seed " << seed;
    }
  }
}

TEST(FeatureRoundTrip, DropsTheLastFrameEyesAndExpressionPast50) {
  const Skeleton skeleton = testing::make_test_skeleton();
  SmplxSequence seq = testing::make_motion({}, 12, 30.0f, 5);
  seq.num_expression = kMaxExpression;
  for (SmplxFrame& f : seq.frames) {
    for (int i = kFeatureExpressionCount; i < kMaxExpression; ++i) f.expression[i] = 0.5f;
  }
  const Encoded e = encode(seq, skeleton);
  EXPECT_EQ(e.rows, 11);  // the last frame only serves as the "next" frame
  const std::vector<SmplxFrame> rebuilt = assemble(e, skeleton);
  for (size_t t = 0; t < rebuilt.size(); ++t) {
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(rebuilt[t].left_eye_pose[i], 0.0f);
      EXPECT_EQ(rebuilt[t].right_eye_pose[i], 0.0f);
    }
    for (int i = 0; i < kFeatureExpressionCount; ++i) {
      EXPECT_FLOAT_EQ(rebuilt[t].expression[i], seq.frames[t].expression[i]);
    }
    for (int i = kFeatureExpressionCount; i < kMaxExpression; ++i) {
      EXPECT_EQ(rebuilt[t].expression[i], 0.0f);
    }
  }
  // The reconstruction starts at the origin facing +Z, whatever the source did.
  float root_rotation[9];
  axis_angle_to_matrix(rebuilt[0].global_orient, root_rotation);
  EXPECT_NEAR(heading_yaw(root_rotation), 0.0f, 1e-5f);
  EXPECT_NEAR(rebuilt[0].translation[0] + skeleton.rest_joints[0][0], 0.0f, 1e-6f);
  EXPECT_NEAR(rebuilt[0].translation[2] + skeleton.rest_joints[0][2], 0.0f, 1e-6f);
}

// Turns the whole motion by `yaw` about +Y through the world origin and shifts it by `shift`.
SmplxSequence moved(const SmplxSequence& seq, const Skeleton& skeleton, float yaw,
                    const float shift[3]) {
  SmplxSequence out = seq;
  float ry[9];
  yaw_to_matrix(yaw, ry);
  for (SmplxFrame& f : out.frames) {
    float r[9], turned[9];
    axis_angle_to_matrix(f.global_orient, r);
    multiply(ry, r, turned);
    matrix_to_axis_angle(turned, f.global_orient);
    // The posed root is rest_root + translation: turn that point, then shift it.
    const float root[3] = {skeleton.rest_joints[0][0] + f.translation[0],
                           skeleton.rest_joints[0][1] + f.translation[1],
                           skeleton.rest_joints[0][2] + f.translation[2]};
    float root_turned[3];
    rotate(ry, root, root_turned);
    for (int i = 0; i < 3; ++i) {
      f.translation[i] = root_turned[i] + shift[i] - skeleton.rest_joints[0][i];
    }
  }
  return out;
}

float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  float m = 0.0f;
  for (size_t i = 0; i < a.size(); ++i) m = std::fmax(m, std::fabs(a[i] - b[i]));
  return m;
}

TEST(FeatureInvariance, TurningAndMovingTheWholeMotionLeavesFeaturesUnchanged) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 40, 30.0f, 8);
  const Encoded base = encode(seq, skeleton);
  const float shift[3] = {3.0f, 0.4f, -7.5f};
  const float no_shift[3] = {0.0f, 0.0f, 0.0f};
  for (float yaw : {0.7f, -2.9f, 3.14159265f}) {
    const Encoded turned = encode(moved(seq, skeleton, yaw, no_shift), skeleton);
    EXPECT_LT(max_difference(base.body, turned.body), 2e-4f) << yaw;
    EXPECT_LT(max_difference(base.hand, turned.hand), 1e-5f) << yaw;
    EXPECT_LT(max_difference(base.face, turned.face), 1e-5f) << yaw;
  }
  const Encoded shifted = encode(moved(seq, skeleton, 0.0f, shift), skeleton);
  EXPECT_LT(max_difference(base.body, shifted.body), 2e-4f);
  // With the floor at world y = 0 instead, a vertical shift shows in the heights.
  FeatureEncoderOptions world_floor;
  world_floor.floor = FloorMode::kWorldZero;
  const Encoded a = encode(seq, skeleton, world_floor);
  const Encoded b = encode(moved(seq, skeleton, 0.0f, shift), skeleton, world_floor);
  EXPECT_NEAR(b.body[kRootHeight] - a.body[kRootHeight], shift[1], 1e-4f);
}

TEST(FeatureLayout, FloorIsTheLowestBodyJointAndHeightsAreAboveIt) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 30, 30.0f, 4);
  const Encoded e = encode(seq, skeleton);
  float lowest = INFINITY;
  for (int t = 0; t < e.rows; ++t) {
    const float* body = &e.body[static_cast<size_t>(t) * kBodyFeatureDim];
    lowest = std::fmin(lowest, body[kRootHeight]);
    for (int j = 0; j < 21; ++j) {
      lowest = std::fmin(lowest, body[kBodyPositionsSegment.offset + 3 * j + 1]);
    }
  }
  // The lowest joint over the sequence sits at height 0 (here it is not in the dropped frame).
  EXPECT_NEAR(lowest, 0.0f, 1e-5f);
}

TEST(FeatureLayout, SegmentsTileEachBlock) {
  int offset = 0;
  for (const FeatureSegment& s : kBodySegments) {
    EXPECT_EQ(s.offset, offset) << s.name;
    offset += s.length;
  }
  EXPECT_EQ(offset, kBodyFeatureDim);
  offset = 0;
  for (const FeatureSegment& s : kHandSegments) {
    EXPECT_EQ(s.offset, offset) << s.name;
    offset += s.length;
  }
  EXPECT_EQ(offset, kHandFeatureDim);
  offset = 0;
  for (const FeatureSegment& s : kFaceSegments) {
    EXPECT_EQ(s.offset, offset) << s.name;
    offset += s.length;
  }
  EXPECT_EQ(offset, kFaceFeatureDim);
  EXPECT_EQ(kWholeBodyFeatureDim, 496);
}

TEST(FootContact, PlantedFootHasContactAndSwingingFootHasNone) {
  const Skeleton skeleton = testing::make_test_skeleton();
  // Standing still on the left leg while the right leg kicks back and forth fast.
  SmplxSequence seq;
  seq.fps = 30.0f;
  seq.frames.resize(30);
  for (int t = 0; t < 30; ++t) {
    const float angle = 0.8f * std::sin(2.0f * 3.14159265f * 1.5f * t / 30.0f);
    const float aa[3] = {angle, 0.0f, 0.0f};
    for (int i = 0; i < 3; ++i) seq.frames[t].body_pose[2 - 1][i] = aa[i];  // right hip
  }
  const Encoded e = encode(seq, skeleton);
  int swinging_frames = 0;
  for (int t = 0; t < e.rows; ++t) {
    const float* contacts =
        &e.body[static_cast<size_t>(t) * kBodyFeatureDim + kBodyContactsSegment.offset];
    EXPECT_EQ(contacts[0], 1.0f) << t;  // left ankle
    EXPECT_EQ(contacts[1], 1.0f) << t;  // left foot
    // The right foot: contact exactly when its squared step is under 0.002 m^2.
    float p0[kNumJoints][3], p1[kNumJoints][3], l[kNumJoints][9];
    testing::pose_positions(skeleton, seq.frames[t], p0, l);
    testing::pose_positions(skeleton, seq.frames[t + 1], p1, l);
    for (int c = 2; c < 4; ++c) {
      const int j = kFootContactJoints[c];
      float d2 = 0.0f;
      for (int i = 0; i < 3; ++i) d2 += (p1[j][i] - p0[j][i]) * (p1[j][i] - p0[j][i]);
      EXPECT_EQ(contacts[c], d2 < 0.002f ? 1.0f : 0.0f) << t;
    }
    if (contacts[3] == 0.0f) ++swinging_frames;
  }
  EXPECT_GT(swinging_frames, 5);  // the fixture really swings
}

// Applies `delta` (axis-angle) after the 6D rotation of `joint` in every body feature frame.
void perturb_rotation(Encoded* e, int joint, const float delta[3]) {
  float d[9];
  axis_angle_to_matrix(delta, d);
  for (int t = 0; t < e->rows; ++t) {
    float* six = &e->body[static_cast<size_t>(t) * kBodyFeatureDim + kBodyRotationsSegment.offset +
                          6 * (joint - 1)];
    float r[9], rd[9];
    rotation_6d_to_matrix(six, r);
    multiply(r, d, rd);
    matrix_to_rotation_6d(rd, six);
  }
}

TEST(MotionAssembler, LegsFollowPredictedPositionsWhenRotationsDisagree) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 30, 30.0f, 6);
  Encoded e = encode(seq, skeleton);
  const float swing[3] = {0.3f, 0.0f, 0.2f};
  for (int joint : {1, 2, 4, 5, 7, 8}) perturb_rotation(&e, joint, swing);
  const Canonicaliser canon(skeleton, seq);
  AssemblerOptions rotations_only;
  rotations_only.legs_from_positions = false;
  const std::vector<SmplxFrame> from_positions = assemble(e, skeleton);
  const std::vector<SmplxFrame> from_rotations = assemble(e, skeleton, rotations_only);
  float worst_positions = 0.0f, worst_rotations = 0.0f;
  for (int t = 0; t < e.rows; ++t) {
    float p0[kNumJoints][3], p1[kNumJoints][3], p2[kNumJoints][3], l[kNumJoints][9];
    testing::pose_positions(skeleton, seq.frames[t], p0, l);
    testing::pose_positions(skeleton, from_positions[t], p1, l);
    testing::pose_positions(skeleton, from_rotations[t], p2, l);
    for (int j : {4, 5, 7, 8, 10, 11}) {
      float c[3];
      canon.position(p0[j], c);
      for (int i = 0; i < 3; ++i) {
        worst_positions = std::fmax(worst_positions, std::fabs(c[i] - p1[j][i]));
        worst_rotations = std::fmax(worst_rotations, std::fabs(c[i] - p2[j][i]));
      }
    }
  }
  EXPECT_LT(worst_positions, 1e-3f);  // feet stay where the positions put them
  EXPECT_GT(worst_rotations, 0.05f);  // trusting the bad rotations would move them
}

TEST(MotionAssembler, LegTwistAboutTheBoneComesFromThePredictedRotation) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 10, 30.0f, 12);
  Encoded e = encode(seq, skeleton);
  // Twist the left knee about its own bone (knee -> ankle, in the knee's rest frame).
  float bone[3];
  for (int i = 0; i < 3; ++i) bone[i] = skeleton.rest_joints[7][i] - skeleton.rest_joints[4][i];
  const float n = std::sqrt(bone[0] * bone[0] + bone[1] * bone[1] + bone[2] * bone[2]);
  const float twist[3] = {0.4f * bone[0] / n, 0.4f * bone[1] / n, 0.4f * bone[2] / n};
  perturb_rotation(&e, 4, twist);
  const std::vector<SmplxFrame> rebuilt = assemble(e, skeleton);
  for (int t = 0; t < e.rows; ++t) {
    float expected[9];
    rotation_6d_to_matrix(
        &e.body[static_cast<size_t>(t) * kBodyFeatureDim + kBodyRotationsSegment.offset + 6 * 3],
        expected);
    float got[9];
    axis_angle_to_matrix(rebuilt[t].body_pose[4 - 1], got);
    // The twist leaves the bone where it was, so the solve keeps the twisted rotation.
    EXPECT_LT(rotation_angle_between(expected, got), 0.05f * kDegree) << t;
  }
}

TEST(MotionAssembler, UpperBodyFollowsPredictedRotationsNotPositions) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 10, 30.0f, 13);
  Encoded e = encode(seq, skeleton);
  const std::vector<SmplxFrame> clean = assemble(e, skeleton);
  for (int t = 0; t < e.rows; ++t) {
    for (int j = 12; j <= 21; ++j) {  // neck, collars, head, arms
      for (int i = 0; i < 3; ++i) {
        e.body[static_cast<size_t>(t) * kBodyFeatureDim + kBodyPositionsSegment.offset +
               3 * (j - 1) + i] += 0.2f;
      }
    }
  }
  const std::vector<SmplxFrame> noisy = assemble(e, skeleton);
  for (int t = 0; t < e.rows; ++t) {
    for (int j = 12; j <= 21; ++j) {
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(noisy[t].body_pose[j - 1][i], clean[t].body_pose[j - 1][i]);
      }
    }
  }
}

TEST(MotionAssembler, StreamingFramesMatchTheSequenceAndResetRestarts) {
  const Skeleton skeleton = testing::make_test_skeleton();
  const SmplxSequence seq = testing::make_motion({}, 20, 30.0f, 14);
  const Encoded e = encode(seq, skeleton);
  const std::vector<SmplxFrame> whole = assemble(e, skeleton);
  MotionAssembler assembler(skeleton);
  for (int pass = 0; pass < 2; ++pass) {
    assembler.reset();
    for (int t = 0; t < e.rows; ++t) {
      SmplxFrame f;
      float local[kNumJoints][9];
      ASSERT_TRUE(assembler
                      .assemble_frame(&e.body[static_cast<size_t>(t) * kBodyFeatureDim],
                                      &e.hand[static_cast<size_t>(t) * kHandFeatureDim],
                                      &e.face[static_cast<size_t>(t) * kFaceFeatureDim], &f, local)
                      .is_ok());
      for (int i = 0; i < 3; ++i) {
        EXPECT_EQ(f.translation[i], whole[t].translation[i]);
        EXPECT_EQ(f.global_orient[i], whole[t].global_orient[i]);
      }
      float from_aa[9];
      axis_angle_to_matrix(f.body_pose[0], from_aa);
      EXPECT_LT(rotation_angle_between(from_aa, local[1]), 1e-4f);
    }
  }
}

TEST(MotionAssembler, NonFiniteFeatureIsRejectedNamingTheBlockAndKeepsState) {
  const Skeleton skeleton = testing::make_test_skeleton();
  MotionAssembler assembler(skeleton);
  std::vector<float> body(kBodyFeatureDim, 0.0f), face(kFaceFeatureDim, 0.0f);
  body[kRootVelocityZ] = 0.1f;
  face[10] = NAN;
  SmplxFrame f;
  const Status s = assembler.assemble_frame(body.data(), nullptr, face.data(), &f);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("face"), std::string::npos) << s.message();
  EXPECT_EQ(assembler.next_root_z(), 0.0f);
  EXPECT_TRUE(assembler.assemble_frame(body.data(), nullptr, nullptr, &f).is_ok());
  EXPECT_NEAR(assembler.next_root_z(), 0.1f, 1e-7f);
}

TEST(MotionAssembler, ArbitraryFiniteFeaturesGiveFiniteParameters) {
  // A model can predict anything: zeros (degenerate 6D and positions) and random values must
  // still give finite SMPL-X parameters.
  const Skeleton skeleton = testing::make_test_skeleton();
  MotionAssembler assembler(skeleton);
  std::mt19937 rng(77);
  std::uniform_real_distribution<float> value(-2.0f, 2.0f);
  std::vector<float> body(kBodyFeatureDim), hand(kHandFeatureDim), face(kFaceFeatureDim);
  for (int trial = 0; trial < 50; ++trial) {
    for (float& v : body) v = trial == 0 ? 0.0f : value(rng);
    for (float& v : hand) v = trial == 0 ? 0.0f : value(rng);
    for (float& v : face) v = trial == 0 ? 0.0f : value(rng);
    SmplxFrame f;
    ASSERT_TRUE(assembler.assemble_frame(body.data(), hand.data(), face.data(), &f).is_ok());
    const float* values = reinterpret_cast<const float*>(&f);
    for (size_t i = 0; i < sizeof(SmplxFrame) / sizeof(float); ++i) {
      ASSERT_TRUE(std::isfinite(values[i])) << "trial " << trial << " float " << i;
    }
  }
}

TEST(FeatureEncoder, RejectsWrongFrameRateAndTooFewFramesByName) {
  const Skeleton skeleton = testing::make_test_skeleton();
  SmplxSequence seq = testing::make_motion({}, 5, 60.0f, 1);
  std::vector<float> body(5 * kBodyFeatureDim);
  Status s = encode_features(seq.view(), skeleton, {}, body.data(), nullptr, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("fps"), std::string::npos) << s.message();
  seq.fps = 30.0f;
  seq.frames.resize(1);
  s = encode_features(seq.view(), skeleton, {}, body.data(), nullptr, nullptr);
  EXPECT_NE(std::string(s.message()).find("num_frames"), std::string::npos) << s.message();
}

}  // namespace
}  // namespace t2mx::motion
