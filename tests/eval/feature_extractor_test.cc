// The evaluator's contrastive extractors and the benchmark rows that need no trained run, on a
// small whole-body synthetic benchmark the test writes: held-out captions find their own motion
// far above chance, a saved extractor embeds exactly as the one saved, an embedding does not
// depend on the batch it was computed in, the real row beats the memorisation baseline, and the
// runtime row scores the device runtime's motions of a converted run (and only of that run).
#include "training/eval/feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "converter/model_writer/model_file_builder.h"
#include "converter/model_writer/model_serializer.h"
#include "converter/torch_import/run_reader.h"
#include "runtime/motion/feature_layout.h"
#include "tests/support/scratch_files.h"
#include "tests/train/tiny_run_fixture.h"
#include "training/data/synth/synth_dataset_writer.h"
#include "training/eval/eval_run.h"
#include "training/eval/runtime_generation.h"

namespace t2mx::eval {
namespace {

class FeatureExtractorTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new std::string(test_support::scratch_folder("extractor"));
    synth::SynthOptions options;
    options.seed = 9;
    // Whole-body captions to score, and high-quality bodies for a tiny run's body expert.
    options.subsets = {synth::SynthSubset::kWholeBodyLowerQuality,
                       synth::SynthSubset::kBodyHandHighQuality};
    synth::SynthWriteOptions write;
    write.path = data_path();
    write.count = 560;
    ASSERT_TRUE(synth::write_synth_dataset(options, write).is_ok());
    auto dataset = data::PackedDataset::open(data_path());
    ASSERT_TRUE(dataset.ok());
    auto trained = FeatureExtractor::train(dataset.value(), quick(ExtractorKind::kTextMotion, 80));
    ASSERT_TRUE(trained.ok()) << trained.status().message();
    extractor_ = new FeatureExtractor(std::move(trained).value());
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*folder_);
    delete folder_;
    delete extractor_;
  }
  static std::string data_path() { return *folder_ + "/synth.t2mxdata"; }
  static ExtractorOptions quick(ExtractorKind kind, int steps) {
    ExtractorOptions o;
    o.kind = kind;
    o.width = 32;
    o.steps = steps;
    o.batch_size = 32;
    o.learning_rate = 3e-3f;
    o.max_frames = 128;  // random crops: a quarter of the work of whole motions
    return o;
  }
  // `config` trained for 2 steps on the suite's data into FOLDER/name (what the row tests score).
  static Status train_tiny_run(const std::string& name, const models::ModelConfig& config,
                               std::string* run_dir) {
    const std::string config_path = *folder_ + "/" + name + ".txt";
    std::ofstream(config_path) << models::config_to_text(config);
    train::StageRunOptions run;
    run.data = data_path();
    run.config = config_path;
    run.out = *folder_ + "/" + name;
    run.steps = 2;
    run.threads = 1;
    run.progress = train::TrainingProgress::Mode::kQuiet;
    *run_dir = run.out;
    return train::run_all(run);
  }
  static std::string* folder_;
  static FeatureExtractor* extractor_;
};
std::string* FeatureExtractorTest::folder_ = nullptr;
FeatureExtractor* FeatureExtractorTest::extractor_ = nullptr;

struct HeldOut {
  std::vector<std::string> captions;
  std::vector<MotionRows> motions;
};
HeldOut held_out(const data::PackedDataset& dataset, const FeatureExtractor& e) {
  HeldOut h;
  for (const std::size_t i : e.usable_samples(dataset, data::Split::kTest)) {
    const data::PackedSampleView s = dataset.sample(i);
    h.captions.emplace_back(s.texts[0]);
    h.motions.push_back(motion_rows(s));
  }
  return h;
}

TEST_F(FeatureExtractorTest, HeldOutCaptionsFindTheirOwnMotionFarAboveChance) {
  auto dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  const HeldOut h = held_out(dataset.value(), *extractor_);
  ASSERT_GE(h.captions.size(), 32u);
  const EmbeddingMatrix texts = extractor_->embed_texts(h.captions);
  const EmbeddingMatrix motions = extractor_->embed_motions(h.motions, true);
  ASSERT_EQ(texts.rows(), motions.rows());
  const std::vector<double> r = r_precision(texts, motions, 32, 3);
  std::printf("held-out R-precision top-1 %.3f, top-3 %.3f (chance %.3f, %.3f)\n", r[0], r[2],
              1.0 / 32, 3.0 / 32);
  EXPECT_GT(r[0], 8.0 / 32);  // chance is 1/32
  EXPECT_GT(r[2], r[0]);
  for (Eigen::Index i = 0; i < motions.rows(); ++i) EXPECT_NEAR(motions.row(i).norm(), 1.0, 1e-5);
}

TEST_F(FeatureExtractorTest, EmbeddingDoesNotDependOnTheBatchItIsComputedIn) {
  auto dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  const HeldOut h = held_out(dataset.value(), *extractor_);
  const std::vector<MotionRows> some(h.motions.begin(), h.motions.begin() + 9);
  const EmbeddingMatrix together = extractor_->embed_motions(some, true);
  const EmbeddingMatrix alone = extractor_->embed_motions({some[5]}, true);
  EXPECT_LT((together.row(5) - alone.row(0)).norm(), 1e-5);
  const std::vector<std::string> words(h.captions.begin(), h.captions.begin() + 9);
  const EmbeddingMatrix text_together = extractor_->embed_texts(words);
  const EmbeddingMatrix text_alone = extractor_->embed_texts({words[2]});
  EXPECT_LT((text_together.row(2) - text_alone.row(0)).norm(), 1e-5);
}

TEST_F(FeatureExtractorTest, SavedExtractorEmbedsExactlyAsTheOneSaved) {
  auto dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  const std::string path = *folder_ + "/text_motion.extractor";
  ASSERT_TRUE(extractor_->save(path).is_ok());
  auto loaded = FeatureExtractor::load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded.value().kind(), ExtractorKind::kTextMotion);
  const HeldOut h = held_out(dataset.value(), *extractor_);
  EXPECT_EQ(loaded.value().embed_texts(h.captions), extractor_->embed_texts(h.captions));
  EXPECT_EQ(loaded.value().embed_motions(h.motions, true),
            extractor_->embed_motions(h.motions, true));
  // Not an extractor: a clear error, not a crash.
  const std::string other = *folder_ + "/not_an_extractor";
  std::FILE* f = std::fopen(other.c_str(), "wb");
  std::fputs("not a checkpoint", f);
  std::fclose(f);
  EXPECT_FALSE(FeatureExtractor::load(other).ok());
}

TEST_F(FeatureExtractorTest, PairExtractorReadsOnePartPerTowerAndAMissingPartIsTheMean) {
  auto dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  auto pair = FeatureExtractor::train(dataset.value(), quick(ExtractorKind::kBodyHand, 20));
  ASSERT_TRUE(pair.ok()) << pair.status().message();
  const HeldOut h = held_out(dataset.value(), pair.value());
  ASSERT_FALSE(h.motions.empty());
  EXPECT_EQ(pair.value().embed_texts(h.captions).rows(), 0);  // no text tower
  const EmbeddingMatrix body = pair.value().embed_motions(h.motions, false);
  const EmbeddingMatrix hand = pair.value().embed_motions(h.motions, true);
  EXPECT_EQ(body.rows(), hand.rows());
  // A motion without hands embeds as one holding the train mean: all such motions' hand
  // embeddings are equal whatever their body does.
  std::vector<MotionRows> no_hands = {h.motions[0], h.motions[1]};
  const int frames = std::min(h.motions[0].num_frames, h.motions[1].num_frames);
  for (MotionRows& m : no_hands) {
    m.rows[1] = nullptr;
    m.num_frames = frames;
  }
  const EmbeddingMatrix mean_hand = pair.value().embed_motions(no_hands, true);
  EXPECT_LT((mean_hand.row(0) - mean_hand.row(1)).norm(), 1e-6);
  EXPECT_GT((mean_hand.row(0) - hand.row(0)).norm(), 1e-4);
}

TEST_F(FeatureExtractorTest, TooFewTrainSamplesIsAnErrorNamingHowMany) {
  auto dataset = data::PackedDataset::open(data_path());
  ASSERT_TRUE(dataset.ok());
  ExtractorOptions o = quick(ExtractorKind::kTextMotion, 80);
  o.batch_size = 100000;
  auto trained = FeatureExtractor::train(dataset.value(), o);
  ASSERT_FALSE(trained.ok());
  EXPECT_EQ(trained.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(trained.status().message()).find("train samples"), std::string::npos);
}

TEST_F(FeatureExtractorTest, RealRowBeatsTheMemorisationBaselineAndHasNoFidOfItsOwn) {
  const std::string path = *folder_ + "/text_motion.extractor";
  ASSERT_TRUE(extractor_->save(path).is_ok());
  EvalRunOptions o;
  o.data = data_path();
  o.run_dir = *folder_;  // the label classifier is saved here; no models are needed
  o.extractors = *folder_;
  o.rows = {"real", "retrieval"};
  o.repeats = 3;
  o.classifier_options.steps = 120;
  o.classifier_options.channels = 16;
  o.classifier_options.batch_size = 32;
  auto report = run_evaluation(o);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const EvalRunReport& r = report.value();
  ASSERT_EQ(r.rows.size(), 2u);
  EXPECT_GE(r.captions, 32);
  const QualityRow& real = r.rows[0];
  const QualityRow& retrieval = r.rows[1];
  EXPECT_EQ(real.name, "real");
  EXPECT_EQ(real.r_precision[0].repetitions, 3);
  EXPECT_EQ(real.fid.repetitions, 0);  // the reference itself
  EXPECT_EQ(retrieval.fid.repetitions, 3);
  EXPECT_GE(real.r_precision[2].mean, retrieval.r_precision[2].mean);
  EXPECT_GT(real.balanced[0].mean, retrieval.balanced[0].mean);
  EXPECT_GT(real.balanced[0].mean, 3.0 / r.chance_classes[0]);
  const std::string table = report_table(r);
  EXPECT_NE(table.find("| retrieval |"), std::string::npos);
  std::fputs(table.c_str(), stdout);

  o.rows = {"real", "dreams"};
  EXPECT_EQ(run_evaluation(o).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(FeatureExtractorTest, ABodyOnlyRunsHandAndFaceAreNotGeneratedNeverEmptyOrZero) {
  const std::string path = *folder_ + "/text_motion.extractor";
  ASSERT_TRUE(extractor_->save(path).is_ok());
  models::ModelConfig config = train::tiny_config();
  config.gpt.hand_branch = false;
  config.gpt.face_branch = false;
  std::string run_dir;
  const Status trained = train_tiny_run("body_only", config, &run_dir);
  ASSERT_TRUE(trained.is_ok()) << trained.message();

  EvalRunOptions o;
  o.data = data_path();
  o.run_dir = run_dir;
  o.extractors = *folder_;
  o.rows = {"vq", "generated"};
  o.repeats = 2;
  o.mm_captions = 2;
  o.mm_generations = 3;
  o.classifier_options.steps = 10;
  o.classifier_options.channels = 8;
  auto report = run_evaluation(o);
  ASSERT_TRUE(report.ok()) << report.status().message();
  for (const QualityRow& row : report.value().rows) {
    EXPECT_TRUE(row.made[0]) << row.name;
    EXPECT_FALSE(row.made[1]) << row.name;
    EXPECT_FALSE(row.made[2]) << row.name;
    EXPECT_EQ(row.r_precision[0].repetitions, 2) << row.name;
    EXPECT_EQ(row.fid.repetitions, 2) << row.name;
  }
  EXPECT_EQ(report.value().rows[0].multimodality.repetitions, 0);  // vq: one motion a caption
  EXPECT_EQ(report.value().rows[1].multimodality.repetitions, 2);
  const std::string table = report_table(report.value());
  const std::string json = report_json(report.value());
  EXPECT_NE(table.find("| generated | "), std::string::npos);
  EXPECT_NE(table.find("not generated"), std::string::npos) << table;
  EXPECT_NE(json.find("\"hand_gesture\": {\"balanced_accuracy\": \"not generated\""),
            std::string::npos)
      << json;
}

TEST_F(FeatureExtractorTest, TheRuntimeRowScoresTheConvertedRunAndNoOtherRunsFile) {
  ASSERT_TRUE(extractor_->save(*folder_ + "/text_motion.extractor").is_ok());
  // Body and hands (the suite's data has no high-quality face to train a face expert on).
  models::ModelConfig config = train::tiny_config();
  config.gpt.face_branch = false;
  std::string run_dir;
  const Status trained = train_tiny_run("body_hand", config, &run_dir);
  ASSERT_TRUE(trained.is_ok()) << trained.message();
  // The run as t2mx-convert model writes it.
  converter::RunReadOptions read;
  read.run_dir = run_dir;
  auto source = converter::read_run(read);
  ASSERT_TRUE(source.ok()) << source.status().message();
  auto built = converter::build_model_file(*source, {});
  ASSERT_TRUE(built.ok()) << built.status().message();
  const std::string model_path = *folder_ + "/body_hand.t2mx";
  const std::vector<std::uint8_t> bytes = converter::serialize_model(*built->model);
  std::ofstream(model_path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));

  auto generator = RuntimeGenerator::open(model_path, run_dir);
  ASSERT_TRUE(generator.ok()) << generator.status().message();
  GenerationOptions g;
  g.seed = 4;
  g.max_tokens = 12;
  auto a = generator->generate("a person waves the right hand and smiles", g);
  auto b = generator->generate("a person waves the right hand and smiles", g);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().message();
  EXPECT_GT(a->num_frames, 0);
  EXPECT_LE(a->body_tokens.size(), 12u);
  EXPECT_EQ(a->body.size(), static_cast<std::size_t>(a->num_frames) * motion::kBodyFeatureDim);
  EXPECT_EQ(a->hand.size(), static_cast<std::size_t>(a->num_frames) * motion::kHandFeatureDim);
  EXPECT_TRUE(a->face.empty());  // the file has no face decoder: the face is at rest
  EXPECT_FALSE(generator->makes(2));
  EXPECT_EQ(a->body, b->body);  // one seed, one motion
  EXPECT_TRUE(
      std::all_of(a->body.begin(), a->body.end(), [](float v) { return std::isfinite(v); }));

  EvalRunOptions o;
  o.data = data_path();
  o.run_dir = run_dir;
  o.extractors = *folder_;
  o.rows = {"runtime"};
  o.runtime_model = model_path;
  o.repeats = 2;
  o.mm_captions = 2;
  o.mm_generations = 3;
  o.generation.max_tokens = 12;
  o.classifier_options.steps = 10;
  o.classifier_options.channels = 8;
  auto report = run_evaluation(o);
  ASSERT_TRUE(report.ok()) << report.status().message();
  const QualityRow& row = report.value().rows.at(0);
  EXPECT_EQ(row.name, "runtime");
  EXPECT_TRUE(row.made[0]);
  EXPECT_TRUE(row.made[1]);
  EXPECT_FALSE(row.made[2]);
  EXPECT_EQ(row.r_precision[0].repetitions, 2);
  EXPECT_EQ(row.fid.repetitions, 2);
  EXPECT_EQ(row.multimodality.repetitions, 2);
  EXPECT_TRUE(std::isfinite(row.fid.mean));

  // Another run's checkpoint: the file is refused.
  const std::string other = *folder_ + "/other_run";
  std::filesystem::create_directories(other);
  std::ofstream(other + "/gpt.ckpt") << "another gpt";
  auto refused = RuntimeGenerator::open(model_path, other);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(std::string(refused.status().message()).find("not converted from this run"),
            std::string::npos)
      << refused.status().message();
  // ... and the evaluation refuses it before training any judge (no classifier is written).
  o.run_dir = other;
  EXPECT_EQ(run_evaluation(o).status().code(), StatusCode::kFailedPrecondition);
  EXPECT_FALSE(std::filesystem::exists(other + "/label_classifier.ckpt"));
  o.run_dir = run_dir;
  // The row without a file to run.
  o.runtime_model.clear();
  EXPECT_EQ(run_evaluation(o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::eval
