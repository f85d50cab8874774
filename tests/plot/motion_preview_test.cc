// Motion previews: key frames are evenly spaced, finger closure measures a curled hand, the
// figure has the rows asked for with each key frame's labels in its title, a closing hand's
// fingertips move towards the palm in the close-up, a smile lifts the schematic's mouth
// corners, and bad input is refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "tools/plot/motion_preview.h"

namespace t2mx::plot {
namespace {

// A simple skeleton: the joints of a T-pose-like tree, each 8 cm from its parent along the
// direction the stand-in rig's bones point (roughly), enough for FK-based drawing.
motion::Skeleton test_skeleton() {
  motion::Skeleton s{};
  for (int j = 0; j < motion::kNumJoints; ++j) {
    const int parent = motion::kSmplxParents[j];
    float d[3] = {0.0f, 0.1f, 0.0f};
    const std::string name = motion::kSmplxJointNames[j];
    const bool left = name.rfind("left_", 0) == 0, right = name.rfind("right_", 0) == 0;
    if (name.find("hip") != std::string::npos || name.find("knee") != std::string::npos ||
        name.find("ankle") != std::string::npos) {
      d[1] = -0.4f;
    }
    if (j >= motion::kLeftHandFirstJoint || name.find("shoulder") != std::string::npos ||
        name.find("elbow") != std::string::npos || name.find("wrist") != std::string::npos ||
        name.find("collar") != std::string::npos) {
      d[0] = left ? 0.08f : (right ? -0.08f : 0.0f);
      d[1] = 0.0f;
    }
    if (j == 0) {
      s.rest_joints[0][0] = 0.0f;
      s.rest_joints[0][1] = 0.9f;
      s.rest_joints[0][2] = 0.0f;
      continue;
    }
    for (int k = 0; k < 3; ++k) s.rest_joints[j][k] = s.rest_joints[parent][k] + d[k];
  }
  return s;
}

// 60 frames: the second half has both hands curled (every finger joint bent 1 rad about -z on
// the left, +z on the right: towards the palm) and a smile.
motion::SmplxSequence closing_hands() {
  motion::SmplxSequence sequence;
  sequence.frames.resize(60);
  for (int f = 30; f < 60; ++f) {
    for (int j = 0; j < motion::kJointsPerHand; ++j) {
      sequence.frames[f].left_hand_pose[j][2] = -1.0f;
      sequence.frames[f].right_hand_pose[j][2] = 1.0f;
    }
    sequence.frames[f].expression[0] = 1.0f;  // smile
  }
  return sequence;
}

TEST(MotionPreview, KeyFramesAreEvenlySpacedWithBothEnds) {
  EXPECT_EQ(preview_key_frames(61, 4), (std::vector<int>{0, 20, 40, 60}));
  EXPECT_EQ(preview_key_frames(3, 6), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(preview_key_frames(10, 1), (std::vector<int>{0}));
  EXPECT_TRUE(preview_key_frames(0, 3).empty());
}

TEST(MotionPreview, FingerClosureIsZeroAtRestAndTheMeanJointAngleWhenCurled) {
  const motion::SmplxSequence sequence = closing_hands();
  EXPECT_DOUBLE_EQ(finger_closure(sequence.frames[0], true), 0.0);
  EXPECT_NEAR(finger_closure(sequence.frames[40], true), 1.0, 1e-6);
  EXPECT_NEAR(finger_closure(sequence.frames[40], false), 1.0, 1e-6);
}

TEST(MotionPreview, FigureHasTheRowsAskedForWithEachKeyFramesLabels) {
  MotionPreviewOptions options;
  options.key_frames = 4;
  options.title = "test motion";
  options.spans = {{PreviewTrack::kHand, 1.0, 2.0, "grasp:left_hand"},
                   {PreviewTrack::kBody, 0.0, 0.5, "walk"}};
  Result<Figure> figure = motion_preview(closing_hands(), test_skeleton(), options);
  ASSERT_TRUE(figure.ok()) << figure.status().message();
  // 4 body + 4 hand + 4 face panels, and three time-curve panels.
  ASSERT_EQ(figure->num_panels(), 15u);
  EXPECT_NE(figure->panel(0).title.find("walk"), std::string::npos) << figure->panel(0).title;
  EXPECT_EQ(figure->panel(1).title.find("walk"), std::string::npos);  // 0.66 s: walk is over
  // Key frame 2 is frame 39 = 1.3 s, inside the grasp span.
  EXPECT_NE(figure->panel(4 + 2).title.find("grasp"), std::string::npos) << figure->panel(6).title;
  EXPECT_EQ(figure->panel(12).y.unit, "m/s");
  EXPECT_EQ(figure->panel(13).y.unit, "degrees");
  ASSERT_TRUE(figure->render().ok());

  options.body = options.face = false;
  Result<Figure> hands_only = motion_preview(closing_hands(), test_skeleton(), options);
  ASSERT_TRUE(hands_only.ok());
  EXPECT_EQ(hands_only->num_panels(), 5u);
}

TEST(MotionPreview, TheSideViewAddsARowWhereForwardIsAcrossTheScreen) {
  MotionPreviewOptions options;
  options.key_frames = 3;
  options.hands = options.face = false;
  options.side_view = true;
  const motion::SmplxSequence rest = closing_hands();
  // Both arms turned from the T-pose (along X) straight forward (+Z), about Y.
  motion::SmplxSequence reach = rest;
  for (motion::SmplxFrame& f : reach.frames) {
    f.body_pose[15][1] = -1.5708f;  // left shoulder (joint 16)
    f.body_pose[16][1] = 1.5708f;   // right shoulder (joint 17)
  }
  Result<Figure> figure = motion_preview(reach, test_skeleton(), options);
  Result<Figure> t_pose = motion_preview(rest, test_skeleton(), options);
  ASSERT_TRUE(figure.ok() && t_pose.ok()) << figure.status().message();
  // 3 front + 3 side panels and the speed curves.
  ASSERT_EQ(figure->num_panels(), 7u);
  EXPECT_EQ(figure->panel(3).title, "side, 0.00 s");
  const auto width = [](const Panel& p) {
    double lo = 1e9, hi = -1e9;
    for (const SegmentSet& set : p.segment_sets()) {
      if (set.width < 2.0) continue;  // the ground line and fingers
      for (const Segment& s : set.segments) {
        lo = std::min({lo, s.x0, s.x1});
        hi = std::max({hi, s.x0, s.x1});
      }
    }
    return hi - lo;
  };
  // From the side, arms forward reach across the panel (shoulder to wrist is 0.16 m here) and a
  // T-pose is a thin line, which the front view shows across.
  EXPECT_GT(width(figure->panel(3)), 0.14);
  EXPECT_LT(width(t_pose->panel(3)), 0.02);
  EXPECT_GT(width(t_pose->panel(0)), 0.3);
}

// The lowest point (v) any fingertip of the close-up reaches, in the panel of key frame `c`.
double lowest_finger_point(const Figure& figure, std::size_t panel) {
  double lowest = 1e9;
  for (const SegmentSet& bones : figure.panel(panel).segment_sets()) {
    for (const Segment& s : bones.segments) lowest = std::min({lowest, s.y0, s.y1});
  }
  return lowest;
}

TEST(MotionPreview, ClosingHandsCurlTheirFingersTowardsThePalm) {
  MotionPreviewOptions options;
  options.key_frames = 2;  // frames 0 (open) and 59 (curled)
  options.body = options.face = false;
  Result<Figure> figure = motion_preview(closing_hands(), test_skeleton(), options);
  ASSERT_TRUE(figure.ok());
  const double open = lowest_finger_point(*figure, 0), curled = lowest_finger_point(*figure, 1);
  EXPECT_GT(open, -0.02);    // the flat hand lies about level with its wrist
  EXPECT_LT(curled, -0.05);  // curled fingers hang below it
}

TEST(MotionPreview, SmileLiftsTheMouthCornersOfTheFaceSchematic) {
  MotionPreviewOptions options;
  options.key_frames = 2;
  options.body = options.hands = false;
  Result<Figure> figure = motion_preview(closing_hands(), test_skeleton(), options);
  ASSERT_TRUE(figure.ok());
  // The upper lip is the face panel's second-to-last line: corners first and last, middle at 8.
  const auto corner_lift = [&](std::size_t panel) {
    const std::vector<LineSeries>& lines = figure->panel(panel).lines();
    const LineSeries& lip = lines[lines.size() - 2];
    return lip.y.front() - lip.y[lip.y.size() / 2];
  };
  EXPECT_LT(corner_lift(0), 0.0);  // neutral: corners slightly below the middle
  EXPECT_GT(corner_lift(1), 0.1);  // smiling: well above it
}

TEST(MotionPreview, EmptySequenceOrNothingToShowIsRefused) {
  EXPECT_EQ(motion_preview(motion::SmplxSequence{}, test_skeleton(), {}).status().code(),
            StatusCode::kInvalidArgument);
  MotionPreviewOptions none;
  none.body = none.hands = none.face = false;
  EXPECT_EQ(motion_preview(closing_hands(), test_skeleton(), none).status().code(),
            StatusCode::kInvalidArgument);
  motion::SmplxSequence bad = closing_hands();
  bad.frames[3].translation[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(motion_preview(bad, test_skeleton(), {}).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::plot
