// Preprocessing: mirror augmentation (motion and text), the jitter measure and filter, the
// seeded split, resampling of labels, normalisation statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>

#include "tests/data/data_fixtures.h"
#include "tests/motion/motion_fixtures.h"
#include "training/data/preprocess/frame_rate.h"
#include "training/data/preprocess/jitter.h"
#include "training/data/preprocess/jitter_sweep.h"
#include "training/data/preprocess/label_combinations.h"
#include "training/data/preprocess/mirror_sample.h"
#include "training/data/preprocess/normalization_stats.h"
#include "training/data/preprocess/split.h"

namespace t2mx::data {
namespace {

MotionSample whole_body_sample(int frames, std::uint32_t seed) {
  MotionSample s;
  s.id = "clip_" + std::to_string(seed);
  s.source = "test";
  s.modalities = {true, true, true};
  s.smplx = testing::whole_body_motion(frames, 30.0f, seed);
  s.texts = {"A person raises the Left hand and turns clockwise",
             "LEFT-handed throw, then a step leftwards"};
  s.labels = {{LabelTrack::kHandGesture, "wave left", 2, 10}};
  return s;
}

TEST(MirrorText, SwapsSidesAndTurnsKeepingCase) {
  const struct {
    const char* in;
    const char* out;
  } cases[] = {
      {"a person waves the left hand", "a person waves the right hand"},
      {"Left-handed throw", "Right-handed throw"},
      {"turns LEFT then Right", "turns RIGHT then Left"},
      {"walks leftward, then rightwards", "walks rightward, then leftwards"},
      {"the leftmost arm", "the rightmost arm"},
      {"spins clockwise", "spins counterclockwise"},
      {"Counterclockwise circle", "Clockwise circle"},
      {"spins counter-clockwise twice", "spins clockwise twice"},
      {"turns anticlockwise", "turns clockwise"},
      {"a bright leftover", "a bright leftover"},  // only whole words change
      {"left,right;left.", "right,left;right."},
      {"", ""},
  };
  for (const auto& c : cases) EXPECT_EQ(mirror_text(c.in), c.out) << c.in;
}

TEST(MirrorText, TwiceIsTheIdentityForCanonicalSpellings) {
  for (const char* text : {"Left hand up, RIGHT foot forward, turning clockwise leftwards",
                           "a left-handed pitcher rotates counterclockwise to the rightmost"}) {
    EXPECT_EQ(mirror_text(mirror_text(text)), text);
  }
}

TEST(MirrorSample, TwiceIsTheIdentityBitForBit) {
  const MotionSample s = whole_body_sample(12, 4);
  MotionSample once, twice;
  ASSERT_TRUE(mirror_sample(s, &once).is_ok());
  ASSERT_TRUE(mirror_sample(once, &twice).is_ok());
  EXPECT_EQ(once.id, "clip_4#mirror");
  EXPECT_TRUE(once.mirrored);
  EXPECT_EQ(once.texts[0], "A person raises the Right hand and turns counterclockwise");
  EXPECT_EQ(once.texts[1], "RIGHT-handed throw, then a step rightwards");
  EXPECT_EQ(once.labels[0].label, "wave right");
  // The left wrist's motion moved to the right wrist, with y and z negated.
  EXPECT_EQ(once.smplx.frames[5].right_hand_pose[3][0], s.smplx.frames[5].left_hand_pose[3][0]);
  EXPECT_EQ(once.smplx.frames[5].right_hand_pose[3][1], -s.smplx.frames[5].left_hand_pose[3][1]);
  EXPECT_EQ(twice.id, s.id);
  EXPECT_FALSE(twice.mirrored);
  EXPECT_EQ(twice.texts, s.texts);
  EXPECT_EQ(twice.labels, s.labels);
  ASSERT_EQ(twice.smplx.frames.size(), s.smplx.frames.size());
  EXPECT_EQ(std::memcmp(twice.smplx.frames.data(), s.smplx.frames.data(),
                        s.smplx.frames.size() * sizeof(motion::SmplxFrame)),
            0);
}

TEST(MirrorSample, HumanMl3dBodyFeaturesAreRefused) {
  MotionSample s;
  s.id = "000001";
  s.form = MotionForm::kHumanMl3dBody;
  MotionSample out;
  EXPECT_EQ(mirror_sample(s, &out).code(), StatusCode::kFailedPrecondition);
}

// The clean motion with per-frame Gaussian noise on every joint rotation (radians per
// axis-angle component) and on the translation (metres), as video-derived capture shows.
motion::SmplxSequence add_noise(const motion::SmplxSequence& clean, float rotation_sigma,
                                float translation_sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> rot(0.0f, rotation_sigma);
  std::normal_distribution<float> tr(0.0f, translation_sigma);
  motion::SmplxSequence noisy = clean;
  for (motion::SmplxFrame& f : noisy.frames) {
    float pose[motion::kNumJoints][3];
    motion::frame_to_full_pose(f, pose);
    for (auto& joint : pose) {
      for (float& v : joint) v += rot(rng);
    }
    motion::full_pose_to_frame(pose, &f);
    for (float& v : f.translation) v += tr(rng);
  }
  return noisy;
}

TEST(Jitter, FilterLowersMeasuredJitterOnNoisyInputAndLeavesCleanInputNearlyUnchanged) {
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const motion::SmplxSequence clean = testing::whole_body_motion(150, 30.0f, 21);
  const motion::SmplxSequence noisy = add_noise(clean, 0.03f, 0.005f, 5);
  motion::SmplxSequence filtered_noisy, filtered_clean;
  ASSERT_TRUE(lowpass_sequence(noisy, kDefaultSmoothingCutoffHz, &filtered_noisy).is_ok());
  ASSERT_TRUE(lowpass_sequence(clean, kDefaultSmoothingCutoffHz, &filtered_clean).is_ok());
  const double j_clean = measure_jitter(clean, skeleton).value();
  const double j_noisy = measure_jitter(noisy, skeleton).value();
  const double j_filtered = measure_jitter(filtered_noisy, skeleton).value();
  const double d_noisy = mean_joint_distance(noisy, clean, skeleton).value();
  const double d_filtered = mean_joint_distance(filtered_noisy, clean, skeleton).value();
  const double d_clean = mean_joint_distance(filtered_clean, clean, skeleton).value();
  RecordProperty("jitter_clean", std::to_string(j_clean));
  RecordProperty("jitter_noisy", std::to_string(j_noisy));
  RecordProperty("jitter_filtered", std::to_string(j_filtered));
  std::printf(
      "jitter clean %.6f noisy %.6f filtered %.6f; distance to clean: noisy %.2f mm, "
      "filtered %.2f mm, filtered clean %.2f mm\n",
      j_clean, j_noisy, j_filtered, d_noisy * 1e3, d_filtered * 1e3, d_clean * 1e3);
  EXPECT_GT(j_noisy, 10.0 * j_clean);      // the noise is what the measure sees
  EXPECT_GE(j_noisy / j_filtered, 5.0);    // the goal: >= 5x less high-frequency energy
  EXPECT_LE(d_filtered - d_noisy, 0.005);  // ... while moving <= 5 mm further from clean
  EXPECT_LT(d_filtered, d_noisy);          // (here it moves closer)
  EXPECT_LT(d_clean, 0.003);               // clean input: joints move < 3 mm on average
  EXPECT_LT(measure_jitter(filtered_clean, skeleton).value(), j_clean + 1e-3);
}

TEST(Jitter, StillMotionStaysExactlyStill) {
  motion::SmplxSequence still = testing::whole_body_motion(1, 30.0f, 8);
  still.frames.assign(40, still.frames[0]);
  motion::SmplxSequence out;
  ASSERT_TRUE(lowpass_sequence(still, 4.0f, &out).is_ok());
  for (const motion::SmplxFrame& f : out.frames) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(f.translation[k], still.frames[0].translation[k], 1e-6f);
      EXPECT_NEAR(f.body_pose[5][k], still.frames[0].body_pose[5][k], 1e-5f);
    }
  }
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  EXPECT_EQ(measure_jitter(still, skeleton).value(), 0.0);
}

TEST(Jitter, SeriesFilterKeepsSlowSinesAndRemovesFastOnes) {
  // 1 Hz passes (gain ~1), 12 Hz is cut (4th-order magnitude at 3x the cutoff: ~1/81).
  std::vector<float> slow(300), fast(300);
  for (int i = 0; i < 300; ++i) {
    slow[i] = std::sin(2.0f * 3.14159265f * 1.0f * i / 30.0f);
    fast[i] = std::sin(2.0f * 3.14159265f * 12.0f * i / 30.0f);
  }
  const std::vector<float> slow_in = slow;
  lowpass_series(slow.data(), 300, 1, 4.0f, 30.0f);
  lowpass_series(fast.data(), 300, 1, 4.0f, 30.0f);
  double slow_err = 0.0, fast_energy = 0.0;
  for (int i = 50; i < 250; ++i) {
    slow_err = std::max(slow_err, double(std::fabs(slow[i] - slow_in[i])));
    fast_energy = std::max(fast_energy, double(std::fabs(fast[i])));
  }
  EXPECT_LT(slow_err, 0.01);
  EXPECT_LT(fast_energy, 0.03);
}

// Found by adversarial testing: `data jitter --cutoff 1e-30` made the padding
// ceil(3 * fps / cutoff) overflow int, then wrote before the buffer.
TEST(Jitter, TinyCutoffPadsWithTheWholeSeriesAndWritesInBounds) {
  std::vector<float> values(40);
  for (int i = 0; i < 40; ++i) values[i] = std::sin(0.3f * i);
  for (float cutoff : {1e-30f, 1e-12f, std::numeric_limits<float>::denorm_min()}) {
    std::vector<float> filtered = values;
    lowpass_series(filtered.data(), 40, 1, cutoff, 30.0f);
    for (float v : filtered) EXPECT_TRUE(std::isfinite(v)) << cutoff;
  }
  motion::SmplxSequence seq = motion::testing::make_motion({}, 12, 30.0f, 4);
  motion::SmplxSequence out;
  ASSERT_TRUE(lowpass_sequence(seq, 1e-30f, &out).is_ok());
  EXPECT_EQ(out.frames.size(), seq.frames.size());
  EXPECT_TRUE(motion::validate_sequence(out.view()).is_ok());
}

TEST(Jitter, SweepChoosesTheHighestCutoffMeetingBothGoals) {
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  std::vector<motion::SmplxSequence> clean, noisy;
  for (std::uint32_t seed = 0; seed < 3; ++seed) {
    clean.push_back(testing::whole_body_motion(120, 30.0f, 40 + seed));
    noisy.push_back(add_noise(clean.back(), 0.03f, 0.005f, 90 + seed));
  }
  std::vector<JitterPair> pairs;
  for (size_t i = 0; i < clean.size(); ++i) pairs.push_back({&noisy[i], &clean[i]});
  const std::vector<float> cutoffs(std::begin(kSweepCutoffsHz), std::end(kSweepCutoffsHz));
  Result<std::vector<JitterSweepRow>> rows = sweep_jitter(pairs, cutoffs, skeleton);
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  for (const JitterSweepRow& r : rows.value()) {
    std::printf("cutoff %4.1f Hz: jitter %.5f -> %.5f (%.1fx), distance %.2f -> %.2f mm\n",
                double(r.cutoff_hz), r.jitter_before, r.jitter_after, r.reduction(),
                r.distance_before_m * 1e3, r.distance_after_m * 1e3);
  }
  // Lower cutoffs remove more energy.
  for (size_t i = 1; i < rows->size(); ++i) {
    EXPECT_LT(rows.value()[i - 1].jitter_after, rows.value()[i].jitter_after);
  }
  const float chosen = choose_cutoff(rows.value());
  EXPECT_EQ(chosen, kDefaultSmoothingCutoffHz);
}

TEST(Split, IsReproducibleFromTheSeedAndIndependentOfOrder) {
  std::vector<std::string> ids;
  for (int i = 0; i < 1000; ++i) ids.push_back("src/clip_" + std::to_string(i));
  const std::vector<Split> none(ids.size(), Split::kUnassigned);
  const std::vector<Split> a = assign_splits(ids, none, 7);
  std::map<Split, int> counts;
  for (Split s : a) ++counts[s];
  EXPECT_EQ(counts[Split::kTrain], 800);
  EXPECT_EQ(counts[Split::kVal], 100);
  EXPECT_EQ(counts[Split::kTest], 100);

  std::vector<size_t> order(ids.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  std::vector<std::string> shuffled;
  for (size_t i : order) shuffled.push_back(ids[i]);
  const std::vector<Split> b = assign_splits(shuffled, none, 7);
  for (size_t k = 0; k < order.size(); ++k) EXPECT_EQ(b[k], a[order[k]]);

  const std::vector<Split> c = assign_splits(ids, none, 8);
  int differ = 0;
  for (size_t i = 0; i < ids.size(); ++i) differ += a[i] != c[i];
  EXPECT_GT(differ, 100);
}

TEST(Split, MirrorsShareTheirOriginalsSplitAndGivenSplitsAreKept) {
  std::vector<std::string> ids;
  std::vector<Split> given;
  for (int i = 0; i < 50; ++i) {
    ids.push_back("m/" + std::to_string(i));
    ids.push_back("m/" + std::to_string(i) + "#mirror");
    given.push_back(Split::kUnassigned);
    given.push_back(Split::kUnassigned);
  }
  ids.push_back("h/000001");
  given.push_back(Split::kVal);
  const std::vector<Split> s = assign_splits(ids, given, 1);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(s[2 * i], s[2 * i + 1]);
  EXPECT_EQ(s.back(), Split::kVal);
}

TEST(FrameRate, ResamplingMovesLabelSpans) {
  MotionSample s = whole_body_sample(61, 2);
  s.smplx.fps = 60.0f;
  s.labels = {{LabelTrack::kBodyAction, "walk", 10, 40}};
  ASSERT_TRUE(resample_sample_to_30fps(&s).is_ok());
  EXPECT_EQ(s.smplx.fps, 30.0f);
  EXPECT_EQ(s.smplx.frames.size(), 31u);
  EXPECT_EQ(s.labels[0].begin_frame, 5);
  EXPECT_EQ(s.labels[0].end_frame, 20);
}

TEST(NormalizationStats, MatchesDirectMeanAndStdAroundLargeOffsets) {
  StatsAccumulator acc(2);
  const float rows[] = {1000.0f, 1.0f, 1002.0f, 3.0f, 1004.0f, 5.0f, 1006.0f, 7.0f};
  acc.add(rows, 2);
  acc.add(rows + 4, 2);
  const ModalityStats s = acc.finish();
  EXPECT_EQ(s.frames, 4u);
  EXPECT_FLOAT_EQ(s.mean[0], 1003.0f);
  EXPECT_FLOAT_EQ(s.mean[1], 4.0f);
  EXPECT_FLOAT_EQ(s.std[0], std::sqrt(5.0f));
  EXPECT_FLOAT_EQ(s.std[1], std::sqrt(5.0f));
}

}  // namespace
}  // namespace t2mx::data

namespace t2mx::data {
namespace {

TEST(LabelCombinations, EveryActionGestureExpressionTripleWithSidesDroppedAndMissingTracksAsDash) {
  const std::vector<TrackLabel> labels = {{LabelTrack::kBodyAction, "wave:left"},
                                          {LabelTrack::kBodyAction, "walk"},
                                          {LabelTrack::kHandGesture, "fist:right_hand"},
                                          {LabelTrack::kBodyAction, "wave:right"}};
  EXPECT_EQ(label_combinations(labels), (std::vector<std::string>{"walk|fist|-", "wave|fist|-"}));
  EXPECT_TRUE(label_combinations(std::vector<TrackLabel>{}).empty());
  LabelSpan smile;
  smile.track = LabelTrack::kFaceExpression;
  smile.label = "smile";
  EXPECT_EQ(label_combinations(std::vector<LabelSpan>{smile}),
            (std::vector<std::string>{"-|-|smile"}));
}

TEST(LabelCombinations, HeldOutCombinationsAreAStableShareChosenByTheSeed) {
  int held = 0, differs = 0;
  for (int i = 0; i < 20000; ++i) {
    const std::string c = "action" + std::to_string(i % 97) + "|g" + std::to_string(i);
    const bool a = combination_held_out(c, 7, 0.1);
    EXPECT_EQ(a, combination_held_out(c, 7, 0.1));
    held += a ? 1 : 0;
    differs += a != combination_held_out(c, 8, 0.1) ? 1 : 0;
  }
  EXPECT_NEAR(held / 20000.0, 0.1, 0.01);
  EXPECT_GT(differs, 2000);  // another seed holds out other combinations
  EXPECT_FALSE(combination_held_out("walk|-|-", 1, 0.0));
  EXPECT_TRUE(combination_held_out("walk|-|-", 1, 1.0));
}

}  // namespace
}  // namespace t2mx::data
