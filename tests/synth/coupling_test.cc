// Coupling between parts, as in real motion: body actions imply hand and face labels, and the
// rendered hands and face really take those shapes during the action.
#include <gtest/gtest.h>

#include "tests/synth/synth_test_support.h"
#include "training/data/synth/face_expressions.h"
#include "training/data/synth/hand_gestures.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

constexpr int kSequences = testing::scaled_count(1500);

std::vector<SynthSample> whole_body(std::uint64_t seed, bool degrade = false) {
  SynthOptions options;
  options.seed = seed;
  options.degrade = degrade;
  options.subsets = {SynthSubset::kWholeBodyLowerQuality};
  return generate_samples(options, 0, kSequences, 2);
}

const SynthLabel* find(const SynthSample& s, Part part, int id, int start, int end) {
  for (const SynthLabel& l : s.labels) {
    if (l.part == part && l.id == id && l.start_frame == start && l.end_frame == end) return &l;
  }
  return nullptr;
}

const SynthLabel* covering(const SynthSample& s, Part part, int id, int frame) {
  for (const SynthLabel& l : s.labels) {
    if (l.part == part && l.id == id && l.start_frame <= frame && frame < l.end_frame) return &l;
  }
  return nullptr;
}

float flexion(const SynthSample& s, Part hand, int frame) {
  const motion::SmplxFrame& f = s.sequence.frames[frame];
  return hand == Part::kLeftHand ? mean_finger_flexion(f.left_hand_pose, true)
                                 : mean_finger_flexion(f.right_hand_pose, false);
}

Part hand_of(Side side) {
  return side == Side::kLeft ? Part::kLeftHand : Part::kRightHand;
}

int mid(const SynthLabel& l) {
  return (l.start_frame + l.end_frame) / 2;
}

TEST(SynthCoupling, ClapOpensBothPalmsAndWaveOpensTheWavingHand) {
  int claps = 0, waves = 0;
  for (const SynthSample& s : whole_body(1)) {
    for (const SynthLabel& l : s.labels) {
      if (l.part != Part::kBody) continue;
      if (l.body() == BodyAction::kClap) {
        for (Part hand : {Part::kLeftHand, Part::kRightHand}) {
          ASSERT_NE(
              find(s, hand, static_cast<int>(HandGesture::kOpenPalm), l.start_frame, l.end_frame),
              nullptr)
              << s.id;
          EXPECT_LT(flexion(s, hand, mid(l)), 0.1f) << s.id;
        }
        ++claps;
      } else if (l.body() == BodyAction::kWave) {
        const Part hand = hand_of(l.side);
        ASSERT_NE(
            find(s, hand, static_cast<int>(HandGesture::kOpenPalm), l.start_frame, l.end_frame),
            nullptr)
            << s.id;
        EXPECT_LT(flexion(s, hand, mid(l)), 0.1f) << s.id;
        ++waves;
      }
    }
  }
  EXPECT_GT(claps, 2);
  EXPECT_GT(waves, 2);
}

TEST(SynthCoupling, PickingUpAndThrowingGrasp) {
  int picks = 0, throws = 0;
  for (const SynthSample& s : whole_body(2)) {
    for (const SynthLabel& l : s.labels) {
      if (l.part != Part::kBody) continue;
      const Part hand = hand_of(l.side);
      const int d = l.end_frame - l.start_frame;
      if (l.body() == BodyAction::kPickUp) {
        // Grasping from the reach to the end, with the fingers half closed.
        const int holding = l.start_frame + d * 7 / 10;
        ASSERT_NE(covering(s, hand, static_cast<int>(HandGesture::kGrasp), holding), nullptr)
            << s.id;
        EXPECT_GT(flexion(s, hand, holding), 0.6f) << s.id;
        EXPECT_LT(flexion(s, hand, holding), 1.2f) << s.id;
        ++picks;
      } else if (l.body() == BodyAction::kThrow) {
        const int wind_up = l.start_frame + d * 3 / 10, after = l.start_frame + d * 8 / 10;
        ASSERT_NE(covering(s, hand, static_cast<int>(HandGesture::kGrasp), wind_up), nullptr)
            << s.id;
        ASSERT_NE(covering(s, hand, static_cast<int>(HandGesture::kOpenPalm), after), nullptr)
            << s.id;
        EXPECT_GT(flexion(s, hand, wind_up), 0.6f) << s.id;
        EXPECT_LT(flexion(s, hand, after), 0.1f) << s.id;
        ++throws;
      }
    }
  }
  EXPECT_GT(picks, 2);
  EXPECT_GT(throws, 2);
}

TEST(SynthCoupling, CheeringIsHappyWithFistsAndFlinchingIsFearful) {
  int cheers = 0, flinches = 0;
  for (const SynthSample& s : whole_body(3)) {
    for (const SynthLabel& l : s.labels) {
      if (l.part != Part::kBody) continue;
      const motion::SmplxFrame& f = s.sequence.frames[mid(l)];
      if (l.body() == BodyAction::kCheer) {
        ASSERT_NE(covering(s, Part::kFace, static_cast<int>(FaceExpression::kHappy), mid(l)),
                  nullptr)
            << s.id;
        EXPECT_GT(f.expression[kSmileCoefficient], 0.5f) << s.id;
        for (Part hand : {Part::kLeftHand, Part::kRightHand}) {
          ASSERT_NE(find(s, hand, static_cast<int>(HandGesture::kFist), l.start_frame, l.end_frame),
                    nullptr)
              << s.id;
          EXPECT_GT(flexion(s, hand, mid(l)), 1.2f) << s.id;
        }
        ++cheers;
      } else if (l.body() == BodyAction::kFlinch) {
        ASSERT_NE(covering(s, Part::kFace, static_cast<int>(FaceExpression::kFearful), mid(l)),
                  nullptr)
            << s.id;
        EXPECT_GT(f.expression[kBrowsUpCoefficient], 0.5f) << s.id;
        EXPECT_GT(f.expression[kFrownCoefficient], 0.25f) << s.id;
        ++flinches;
      }
    }
  }
  EXPECT_GT(cheers, 2);
  EXPECT_GT(flinches, 2);
}

TEST(SynthCoupling, CoupledLabelsAreMarkedAndOnlyWhereThePartExists) {
  SynthOptions options;
  options.seed = 4;
  options.subsets = {SynthSubset::kBodyHighQuality};
  int claps = 0;
  for (const SynthSample& s : generate_samples(options, 0, testing::scaled_count(600), 2)) {
    for (const SynthLabel& l : s.labels) {
      EXPECT_EQ(l.part, Part::kBody) << s.id;  // no hand or face labels without those parts
      claps += l.part == Part::kBody && l.body() == BodyAction::kClap;
    }
  }
  EXPECT_GT(claps, 1);
  for (const SynthSample& s : whole_body(5)) {
    for (const SynthLabel& l : s.labels) {
      if (!l.coupled) continue;
      // A coupled label lies inside the body action that implies it.
      bool inside = false;
      for (const SynthLabel& b : s.labels) {
        inside |=
            b.part == Part::kBody && b.start_frame <= l.start_frame && l.end_frame <= b.end_frame;
      }
      EXPECT_TRUE(inside) << s.id;
    }
  }
}

}  // namespace
}  // namespace t2mx::synth
