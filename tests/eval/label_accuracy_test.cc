// Accuracy and chance levels on constructed predictions; packed label names as classes.
#include "training/eval/label_accuracy.h"

#include <gtest/gtest.h>

#include "training/eval/label_windows.h"

namespace t2mx::eval {
namespace {

TEST(LabelAccuracy, CountsCorrectAndBothChanceLevels) {
  const std::vector<int> truth = {0, 0, 0, 1, 2, 0, 1, 2};
  const std::vector<int> predicted = {0, 1, 0, 1, 1, 0, 2, 2};  // 5 of 8 right
  const AccuracyReport r = score_predictions(truth, predicted, 4);
  EXPECT_EQ(r.count, 8);
  EXPECT_EQ(r.correct, 5);
  EXPECT_DOUBLE_EQ(r.accuracy, 5.0 / 8.0);
  EXPECT_DOUBLE_EQ(r.majority, 4.0 / 8.0);  // class 0
  EXPECT_DOUBLE_EQ(r.uniform, 0.25);
  // Recall per class present: class 0 3/4, class 1 1/2, class 2 1/2 (class 3 never occurs).
  EXPECT_DOUBLE_EQ(r.balanced, (0.75 + 0.5 + 0.5) / 3.0);
}

TEST(LabelAccuracy, BalancedAccuracyOfAlwaysGuessingTheFrequentClassIsChance) {
  // 9 of 10 are class 0: guessing 0 everywhere is 90 % accurate but balanced 1/2.
  const std::vector<int> truth = {0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  const AccuracyReport r = score_predictions(truth, std::vector<int>(10, 0), 2);
  EXPECT_DOUBLE_EQ(r.accuracy, 0.9);
  EXPECT_DOUBLE_EQ(r.balanced, 0.5);
}

TEST(LabelAccuracy, EmptyIsZeroNotNan) {
  const AccuracyReport r = score_predictions({}, {}, 3);
  EXPECT_EQ(r.count, 0);
  EXPECT_EQ(r.accuracy, 0.0);
}

TEST(LabelWindows, PackedLabelNamesMapToPartClassesAndColumns) {
  const PartLabel body = part_label(data::LabelTrack::kBodyAction, "wave:left");
  EXPECT_EQ(body.part, EvalPart::kBody);
  EXPECT_EQ(body.name, "wave:left");
  EXPECT_EQ(body.column_count, 260);
  const PartLabel right = part_label(data::LabelTrack::kHandGesture, "fist:right_hand");
  EXPECT_EQ(right.part, EvalPart::kHand);
  EXPECT_EQ(right.name, "fist");
  EXPECT_EQ(right.column_offset, 90);
  EXPECT_EQ(right.column_count, 90);
  EXPECT_EQ(part_label(data::LabelTrack::kHandGesture, "point:left_hand").column_offset, 0);
  EXPECT_EQ(part_label(data::LabelTrack::kFaceExpression, "happy").name, "happy");
}

TEST(LabelWindows, CopyWindowRepeatsEdgesAndNormalises) {
  // 3 frames x 2 columns; take column 1 over frames -1..3.
  const float rows[6] = {0, 10, 0, 20, 0, 30};
  const std::vector<float> mean = {0.0f, 10.0f}, std = {1.0f, 5.0f};
  float out[5];
  copy_window(rows, 3, 2, 1, 1, -1, 5, mean, std, 1e-3f, out);
  const float expected[5] = {0.0f, 0.0f, 2.0f, 4.0f, 4.0f};
  for (int i = 0; i < 5; ++i) EXPECT_FLOAT_EQ(out[i], expected[i]);
}

}  // namespace
}  // namespace t2mx::eval
