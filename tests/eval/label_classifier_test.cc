// The per-part label classifier on a small synthetic benchmark written by the test (the synth
// generator's own packed file): it must beat chance by far on held-out real motion, and a saved
// classifier must predict exactly as the one that was saved.
#include "training/eval/label_classifier.h"

#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/scratch_files.h"
#include "training/data/synth/synth_dataset_writer.h"

namespace t2mx::eval {
namespace {

class LabelClassifierTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    path_ = new std::string(test_support::scratch_path("synth.t2mxdata"));
    synth::SynthOptions options;
    options.seed = 5;
    options.subsets = {synth::SynthSubset::kBodyHandHighQuality,
                       synth::SynthSubset::kWholeBodyLowerQuality};
    synth::SynthWriteOptions write;
    write.path = *path_;
    write.count = 260;
    ASSERT_TRUE(synth::write_synth_dataset(options, write).is_ok());
  }
  static void TearDownTestSuite() {
    std::remove(path_->c_str());
    std::remove((*path_ + ".labels.jsonl").c_str());
    delete path_;
  }
  static ClassifierOptions quick_options() {
    ClassifierOptions o;
    o.steps = 250;
    o.batch_size = 32;
    o.channels = 32;
    return o;
  }
  static std::string* path_;
};
std::string* LabelClassifierTest::path_ = nullptr;

TEST_F(LabelClassifierTest, HeldOutAccuracyIsFarAboveChanceForEveryPart) {
  auto dataset = data::PackedDataset::open(*path_);
  ASSERT_TRUE(dataset.ok());
  auto classifier = LabelClassifier::train(dataset.value(), quick_options());
  ASSERT_TRUE(classifier.ok()) << classifier.status().message();
  for (EvalPart part : {EvalPart::kBody, EvalPart::kHand, EvalPart::kFace}) {
    ASSERT_TRUE(classifier.value().has_part(part)) << eval_part_name(part);
    const AccuracyReport r = classifier.value().evaluate(dataset.value(), data::Split::kTest, part);
    ASSERT_GT(r.count, 10) << eval_part_name(part);
    EXPECT_GT(r.accuracy, 2.0 * r.majority) << eval_part_name(part);
    EXPECT_GT(r.accuracy, 0.5) << eval_part_name(part);
    std::printf("%s: %d spans, accuracy %.3f, majority %.3f, uniform %.3f\n", eval_part_name(part),
                r.count, r.accuracy, r.majority, r.uniform);
  }
}

TEST_F(LabelClassifierTest, SavedClassifierPredictsTheSame) {
  auto dataset = data::PackedDataset::open(*path_);
  ASSERT_TRUE(dataset.ok());
  ClassifierOptions options = quick_options();
  options.steps = 20;
  auto trained = LabelClassifier::train(dataset.value(), options);
  ASSERT_TRUE(trained.ok());
  const std::string checkpoint = test_support::scratch_path("classifier.ckpt");
  ASSERT_TRUE(trained.value().save(checkpoint).is_ok());
  auto loaded = LabelClassifier::load(checkpoint);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  std::remove(checkpoint.c_str());
  EXPECT_EQ(loaded.value().window(), options.window);
  for (EvalPart part : {EvalPart::kBody, EvalPart::kHand, EvalPart::kFace}) {
    EXPECT_EQ(loaded.value().vocabulary(part).names, trained.value().vocabulary(part).names);
    const AccuracyReport a = trained.value().evaluate(dataset.value(), data::Split::kVal, part);
    const AccuracyReport b = loaded.value().evaluate(dataset.value(), data::Split::kVal, part);
    EXPECT_EQ(a.correct, b.correct) << eval_part_name(part);
    EXPECT_EQ(a.count, b.count);
  }
}

TEST_F(LabelClassifierTest, MissingCheckpointIsAnError) {
  EXPECT_FALSE(LabelClassifier::load(test_support::scratch_path("absent.ckpt")).ok());
}

}  // namespace
}  // namespace t2mx::eval
