// Subset structure (paper Table 2): each subset's modalities, placeholders for the parts it
// lacks, quality flags, lengths, and the shares of a mixed run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

bool hands_are_zero(const motion::SmplxFrame& f) {
  for (int j = 0; j < motion::kJointsPerHand; ++j) {
    for (int k = 0; k < 3; ++k) {
      if (f.left_hand_pose[j][k] != 0.0f || f.right_hand_pose[j][k] != 0.0f) return false;
    }
  }
  return true;
}

bool face_is_zero(const motion::SmplxFrame& f) {
  for (float e : f.expression) {
    if (e != 0.0f) return false;
  }
  return f.jaw_pose[0] == 0.0f && f.jaw_pose[1] == 0.0f && f.jaw_pose[2] == 0.0f;
}

std::vector<SynthSample> of_subset(SynthSubset subset, int count) {
  SynthOptions options;
  options.seed = 31;
  options.subsets = {subset};
  return generate_samples(options, 0, count, 2);
}

TEST(SynthSubsets, EachSubsetCarriesExactlyItsModalities) {
  for (int k = 0; k < kNumSubsets; ++k) {
    const auto subset = static_cast<SynthSubset>(k);
    const SubsetSpec& spec = subset_spec(subset);
    for (const SynthSample& s : of_subset(subset, 200)) {
      ASSERT_EQ(s.subset, subset);
      const data::MotionSample m = to_motion_sample(s);
      EXPECT_TRUE(data::validate_sample(m).is_ok())
          << s.id << ": " << data::validate_sample(m).message();
      EXPECT_EQ(m.modalities.body, spec.body);
      EXPECT_EQ(m.modalities.hand, spec.hand);
      EXPECT_EQ(m.modalities.face, spec.face);
      EXPECT_EQ(m.quality, spec.lower_quality ? data::Quality::kLower : data::Quality::kHigh);
      EXPECT_EQ(m.source, std::string("synth/") + spec.name);
      ASSERT_EQ(m.texts.size(), 1u);
      const int frames = static_cast<int>(s.sequence.frames.size());
      EXPECT_GE(frames, 60) << s.id;
      EXPECT_LE(frames, 300) << s.id;
      bool body_label = false, hand_label = false, face_label = false;
      for (const SynthLabel& l : s.labels) {
        body_label |= l.part == Part::kBody;
        hand_label |= l.part == Part::kLeftHand || l.part == Part::kRightHand;
        face_label |= l.part == Part::kFace;
        EXPECT_GE(l.start_frame, 0);
        EXPECT_LE(l.end_frame, frames);
        EXPECT_GE(l.end_frame - l.start_frame, 15) << s.id;
      }
      EXPECT_EQ(body_label, spec.body) << s.id;  // every body-bearing sequence has an action
      if (!spec.hand) {
        EXPECT_FALSE(hand_label) << s.id;
      }
      EXPECT_EQ(face_label, spec.face) << s.id;
      for (const motion::SmplxFrame& f : s.sequence.frames) {
        if (!spec.hand) {
          EXPECT_TRUE(hands_are_zero(f)) << s.id;
        }
        if (!spec.face) {
          EXPECT_TRUE(face_is_zero(f)) << s.id;
        }
      }
      if (!spec.body) {
        // The placeholder body stands still.
        for (const motion::SmplxFrame& f : s.sequence.frames) {
          EXPECT_EQ(0,
                    std::memcmp(f.body_pose, s.sequence.frames[0].body_pose, sizeof(f.body_pose)));
          for (int k = 0; k < 3; ++k) {
            EXPECT_EQ(f.translation[k], s.sequence.frames[0].translation[k]) << s.id;
          }
        }
      }
      if (::testing::Test::HasFailure()) return;
    }
  }
}

TEST(SynthSubsets, MixedRunFollowsTableTwoShares) {
  SynthOptions options;
  options.seed = 8;
  int counts[kNumSubsets] = {};
  const int n = 3000;
  for (int i = 0; i < n; ++i) {
    // The subset is the first draw of a sequence; generating just that is cheap enough.
    ++counts[static_cast<int>(generate_sample(options, i).subset)];
    if (i == 600) break;  // enough for the coarse check below
  }
  const int drawn = 601;
  float total = 0.0f;
  for (int k = 0; k < kNumSubsets; ++k) total += subset_spec(static_cast<SynthSubset>(k)).share;
  for (int k = 0; k < kNumSubsets; ++k) {
    const float expected = subset_spec(static_cast<SynthSubset>(k)).share / total * drawn;
    EXPECT_NEAR(counts[k], expected, 4.0f * std::sqrt(expected) + 3.0f)
        << subset_spec(static_cast<SynthSubset>(k)).name;
  }
}

TEST(SynthSubsets, SubsetNamesParse) {
  SynthSubset s;
  EXPECT_TRUE(parse_subset("body_hand", &s));
  EXPECT_EQ(s, SynthSubset::kBodyHandHighQuality);
  EXPECT_TRUE(parse_subset("whole_body_lq", &s));
  EXPECT_EQ(s, SynthSubset::kWholeBodyLowerQuality);
  EXPECT_FALSE(parse_subset("bodies", &s));
}

}  // namespace
}  // namespace t2mx::synth
