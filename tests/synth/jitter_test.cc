// The lower-quality subset really is jittery: its high-frequency energy share (the data
// pipeline's own measure, training/data/preprocess/jitter.h) is several times that of its clean
// version, and its expressions are damped; the clean subsets are smooth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "training/data/preprocess/jitter.h"
#include "training/data/synth/synth_generator.h"

namespace t2mx::synth {
namespace {

constexpr int kSequences = 60;

TEST(SynthJitter, LowerQualitySubsetHasMoreHighFrequencyEnergyThanItsCleanVersion) {
  SynthOptions noisy, clean;
  noisy.seed = clean.seed = 17;
  noisy.subsets = clean.subsets = {SynthSubset::kWholeBodyLowerQuality};
  clean.degrade = false;
  std::vector<double> ratios;
  double worst_clean = 0.0;
  for (int i = 0; i < kSequences; ++i) {
    const SynthSample a = generate_sample(noisy, i), b = generate_sample(clean, i);
    ASSERT_EQ(a.sequence.frames.size(), b.sequence.frames.size());
    Result<double> jittery = data::measure_jitter(a.sequence, noisy.skeleton);
    Result<double> smooth = data::measure_jitter(b.sequence, clean.skeleton);
    ASSERT_TRUE(jittery.ok() && smooth.ok());
    ratios.push_back(jittery.value() / std::max(smooth.value(), 1e-9));
    worst_clean = std::max(worst_clean, smooth.value());
  }
  std::sort(ratios.begin(), ratios.end());
  const double median = ratios[ratios.size() / 2];
  std::printf("jitter share ratio noisy/clean: min %.1f median %.1f; worst clean share %.5f\n",
              ratios.front(), median, worst_clean);
  EXPECT_GT(median, 5.0);
  EXPECT_GT(ratios.front(), 1.5);
}

TEST(SynthJitter, HighQualitySubsetsAreSmooth) {
  SynthOptions options;
  options.seed = 18;
  options.subsets = {SynthSubset::kBodyHighQuality, SynthSubset::kBodyHandHighQuality};
  SynthOptions noisy = options;
  noisy.subsets = {SynthSubset::kWholeBodyLowerQuality};
  double clean_sum = 0.0, noisy_sum = 0.0;
  for (int i = 0; i < kSequences; ++i) {
    clean_sum +=
        data::measure_jitter(generate_sample(options, i).sequence, options.skeleton).value();
    noisy_sum += data::measure_jitter(generate_sample(noisy, i).sequence, noisy.skeleton).value();
  }
  EXPECT_LT(clean_sum / kSequences, 0.25 * noisy_sum / kSequences);
}

TEST(SynthJitter, LowerQualityExpressionsAreDamped) {
  SynthOptions noisy, clean;
  noisy.seed = clean.seed = 19;
  noisy.subsets = clean.subsets = {SynthSubset::kWholeBodyLowerQuality};
  clean.degrade = false;
  int compared = 0;
  for (int i = 0; i < kSequences; ++i) {
    const SynthSample a = generate_sample(noisy, i), b = generate_sample(clean, i);
    float peak_noisy = 0.0f, peak_clean = 0.0f;
    for (std::size_t f = 0; f < a.sequence.frames.size(); ++f) {
      for (int c = 0; c < motion::kDefaultExpression; ++c) {
        peak_noisy = std::max(peak_noisy, std::fabs(a.sequence.frames[f].expression[c]));
        peak_clean = std::max(peak_clean, std::fabs(b.sequence.frames[f].expression[c]));
      }
    }
    if (peak_clean < 0.1f) continue;
    EXPECT_LE(peak_noisy, 0.56f * peak_clean) << a.id;
    EXPECT_GT(peak_noisy, 0.2f * peak_clean) << a.id;
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace t2mx::synth
