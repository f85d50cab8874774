// Determinism: the same seed gives byte-identical samples and files for any thread count and
// any range; another seed gives other motion.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

#include "tests/support/scratch_files.h"
#include "training/data/packed/packed_dataset.h"
#include "training/data/synth/synth_dataset_writer.h"

namespace t2mx::synth {
namespace {

void expect_same(const SynthSample& a, const SynthSample& b) {
  ASSERT_EQ(a.id, b.id);
  EXPECT_EQ(a.subset, b.subset);
  EXPECT_EQ(a.caption, b.caption);
  ASSERT_EQ(a.sequence.frames.size(), b.sequence.frames.size());
  EXPECT_EQ(0, std::memcmp(a.sequence.frames.data(), b.sequence.frames.data(),
                           a.sequence.frames.size() * sizeof(motion::SmplxFrame)))
      << a.id;
  ASSERT_EQ(a.labels.size(), b.labels.size());
  for (std::size_t i = 0; i < a.labels.size(); ++i) {
    EXPECT_EQ(a.labels[i].id, b.labels[i].id);
    EXPECT_EQ(a.labels[i].start_frame, b.labels[i].start_frame);
    EXPECT_EQ(a.labels[i].intensity, b.labels[i].intensity);
  }
  EXPECT_EQ(a.airborne, b.airborne);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(SynthDeterminism, SameSeedGivesIdenticalSamplesForAnyThreadCount) {
  SynthOptions options;
  options.seed = 123;
  const std::vector<SynthSample> one = generate_samples(options, 0, 96, 1);
  for (int threads : {2, 3, 7}) {
    const std::vector<SynthSample> many = generate_samples(options, 0, 96, threads);
    ASSERT_EQ(one.size(), many.size());
    for (std::size_t i = 0; i < one.size(); ++i) expect_same(one[i], many[i]);
  }
  // Any range gives the same sequences for the same indices.
  const std::vector<SynthSample> part = generate_samples(options, 40, 10, 2);
  for (int i = 0; i < 10; ++i) expect_same(one[40 + i], part[i]);
}

TEST(SynthDeterminism, OtherSeedsGiveOtherMotion) {
  SynthOptions a, b;
  a.seed = 1;
  b.seed = 2;
  int differing = 0;
  for (int i = 0; i < 20; ++i) {
    const SynthSample x = generate_sample(a, i), y = generate_sample(b, i);
    differing += x.caption != y.caption || x.sequence.frames.size() != y.sequence.frames.size();
  }
  EXPECT_GE(differing, 18);
}

TEST(SynthDeterminism, WrittenFilesAreByteIdenticalForAnyThreadCount) {
  SynthOptions options;
  options.seed = 99;
  SynthWriteOptions write;
  write.count = 40;
  write.chunk = 16;  // several chunks, so the pipeline is exercised
  write.threads = 1;
  write.path = test_support::scratch_path("one.t2mxdata");
  ASSERT_TRUE(write_synth_dataset(options, write).is_ok());
  SynthWriteOptions parallel = write;
  parallel.threads = 3;
  parallel.path = test_support::scratch_path("three.t2mxdata");
  int progress_calls = 0;
  parallel.progress = [&](int done, int total) {
    ++progress_calls;
    EXPECT_EQ(total, 40);
    EXPECT_LE(done, total);
  };
  ASSERT_TRUE(write_synth_dataset(options, parallel).is_ok());
  EXPECT_EQ(progress_calls, 3);
  const std::string a = read_all(write.path), b = read_all(parallel.path);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  EXPECT_EQ(read_all(write.path + ".labels.jsonl"), read_all(parallel.path + ".labels.jsonl"));

  // The packed file reads back with the generator's captions, modalities and labels.
  Result<data::PackedDataset> dataset = data::PackedDataset::open(write.path);
  ASSERT_TRUE(dataset.ok()) << dataset.status().message();
  ASSERT_EQ(dataset->num_samples(), 40u);
  const std::vector<SynthSample> samples = generate_samples(options, 0, 40, 2);
  for (std::size_t i = 0; i < 40; ++i) {
    const data::PackedSampleView v = dataset->sample(i);
    const data::MotionSample expected = to_motion_sample(samples[i]);
    EXPECT_EQ(v.id, expected.id);
    ASSERT_EQ(v.texts.size(), 1u);
    EXPECT_EQ(v.texts[0], expected.texts[0]);
    EXPECT_EQ(v.modalities, expected.modalities);
    EXPECT_EQ(v.motion_frames, static_cast<int>(samples[i].sequence.frames.size()));
    ASSERT_EQ(v.labels.size(), expected.labels.size());
    for (std::size_t k = 0; k < v.labels.size(); ++k) {
      EXPECT_EQ(v.labels[k].label, expected.labels[k].label);
      EXPECT_EQ(v.labels[k].begin_frame, expected.labels[k].begin_frame);
      // The generator's intensity, as labels.jsonl has it, survives the packed file.
      EXPECT_EQ(expected.labels[k].intensity, samples[i].labels[k].intensity);
      EXPECT_EQ(v.labels[k].intensity, samples[i].labels[k].intensity);
      EXPECT_GT(v.labels[k].intensity, 0.0f);
      EXPECT_LE(v.labels[k].intensity, 1.0f);
    }
  }
  // The labels file has one line per sample, in order.
  const std::string jsonl = read_all(write.path + ".labels.jsonl");
  std::size_t lines = 0, at = 0;
  for (std::size_t nl; (nl = jsonl.find('\n', at)) != std::string::npos; at = nl + 1, ++lines) {
    const std::string prefix = "{\"id\": \"" + samples[lines].id + "\"";
    EXPECT_EQ(jsonl.compare(at, prefix.size(), prefix), 0);
    const std::string line = jsonl.substr(at, nl - at);
    for (const SynthLabel& l : samples[lines].labels) {
      char intensity[48];
      std::snprintf(intensity, sizeof(intensity), "\"intensity\": %.4f",
                    static_cast<double>(l.intensity));
      EXPECT_NE(line.find(intensity), std::string::npos) << line;
    }
  }
  EXPECT_EQ(lines, 40u);
  for (const std::string& p : {write.path, parallel.path}) {
    std::remove(p.c_str());
    std::remove((p + ".labels.jsonl").c_str());
  }
}

TEST(SynthWriter, UnwritablePathIsAnIoErrorNamingIt) {
  SynthOptions options;
  SynthWriteOptions write;
  write.count = 3;
  write.path = test_support::scratch_path("missing_dir") + "/out.t2mxdata";
  const Status status = write_synth_dataset(options, write);
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(status.message()).find("missing_dir"), std::string::npos)
      << status.message();
  write.path = test_support::scratch_path("negative.t2mxdata");
  write.count = -1;
  EXPECT_EQ(write_synth_dataset(options, write).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::synth
