// The packed dataset: written from samples, it reads back equal to its source (features from
// runtime/motion, texts, masks, labels, flags, statistics); a corrupt file is refused with the
// field named; writing is atomic and leaves no temp files. A sample turns back into the SMPL-X
// motion its features describe (data export), is found by caption, and describes itself as JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>

#include "runtime/motion/feature_encoder.h"
#include "runtime/motion/humanml3d.h"
#include "tests/data/data_fixtures.h"
#include "tests/motion/motion_fixtures.h"
#include "training/data/packed/packed_dataset.h"
#include "training/data/packed/packed_sample_motion.h"
#include "training/data/packed/packed_writer.h"
#include "training/data/preprocess/normalization_stats.h"

namespace t2mx::data {
namespace {

using testing::ScratchFolder;

std::vector<MotionSample> source_samples(const motion::Skeleton& skeleton) {
  std::vector<MotionSample> samples;
  for (int i = 0; i < 6; ++i) {
    MotionSample s;
    s.id = "whole_" + std::to_string(i);
    s.source = i < 3 ? "idea400" : "grab";
    s.quality = i < 3 ? Quality::kLower : Quality::kHigh;
    s.modalities = {true, i >= 3 || i == 0, i < 3};
    s.smplx = testing::whole_body_motion(12 + i, 30.0f, 100 + i);
    s.texts = {"text " + std::to_string(i), "a second description"};
    s.mirrored = i == 2;
    if (i == 1)
      s.labels = {{LabelTrack::kBodyAction, "walk", 0, 5, 0.375f},
                  {LabelTrack::kFaceExpression, "smile", 3, 13}};  // intensity 1 by default
    samples.push_back(std::move(s));
  }
  MotionSample face;
  face.id = "baum/s01";
  face.source = "baum";
  face.modalities = {false, false, true};
  face.smplx = testing::whole_body_motion(9, 30.0f, 7);
  face.texts = {"happiness"};
  samples.push_back(std::move(face));

  MotionSample h;
  h.id = "000001";
  h.source = "humanml3d";
  h.split = Split::kTest;
  h.form = MotionForm::kHumanMl3dBody;
  h.modalities = {true, false, false};
  int frames = 0;
  const std::vector<float> f263 =
      testing::humanml3d_features(testing::whole_body_motion(21, 20.0f, 3), skeleton, &frames);
  h.num_body_frames = motion::humanml3d_body_frames_at_30fps(frames);
  h.body_features.resize(static_cast<size_t>(h.num_body_frames) * 260);
  EXPECT_TRUE(
      motion::humanml3d_to_body_features(f263.data(), frames, h.body_features.data()).is_ok());
  h.texts = {"a man walks"};
  samples.push_back(std::move(h));
  return samples;
}

Status write_packed(const std::string& path, const std::vector<MotionSample>& samples,
                    const motion::Skeleton& skeleton, std::uint64_t seed) {
  T2MX_ASSIGN_OR_RETURN(std::unique_ptr<PackedDatasetWriter> writer,
                        PackedDatasetWriter::create(path, &skeleton));
  for (const MotionSample& s : samples) T2MX_RETURN_IF_ERROR(writer->add(s));
  return writer->finish(seed);
}

TEST(PackedDataset, ReadsBackEqualToItsSource) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::vector<MotionSample> samples = source_samples(skeleton);
  const std::string path = dir.file("all.t2mxdata");
  ASSERT_TRUE(write_packed(path, samples, skeleton, 5).is_ok());
  Result<PackedDataset> opened = PackedDataset::open(path);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  const PackedDataset& d = opened.value();
  ASSERT_EQ(d.num_samples(), samples.size());
  EXPECT_EQ(d.header().split_seed, 5u);

  StatsAccumulator body(260), hand(180), face(56);
  for (size_t i = 0; i < samples.size(); ++i) {
    const MotionSample& s = samples[i];
    const PackedSampleView v = d.sample(i);
    EXPECT_EQ(v.id, s.id);
    EXPECT_EQ(v.source, s.source);
    ASSERT_EQ(v.texts.size(), s.texts.size());
    for (size_t k = 0; k < s.texts.size(); ++k) EXPECT_EQ(v.texts[k], s.texts[k]);
    ASSERT_EQ(v.labels.size(), s.labels.size());
    for (size_t k = 0; k < s.labels.size(); ++k) {
      EXPECT_EQ(v.labels[k].track, s.labels[k].track);
      EXPECT_EQ(v.labels[k].label, s.labels[k].label);
      EXPECT_EQ(v.labels[k].begin_frame, s.labels[k].begin_frame);
      EXPECT_EQ(v.labels[k].end_frame, s.labels[k].end_frame);
      EXPECT_EQ(v.labels[k].intensity, s.labels[k].intensity);
    }
    EXPECT_EQ(v.modalities, s.modalities) << s.id;
    EXPECT_EQ(v.form, s.form);
    EXPECT_EQ(v.quality, s.quality);
    EXPECT_EQ(v.mirrored, s.mirrored);
    EXPECT_NE(v.split, Split::kUnassigned);
    if (s.split != Split::kUnassigned) {
      EXPECT_EQ(v.split, s.split);
    }

    std::vector<float> eb, eh, ef;
    int frames = 0;
    if (s.form == MotionForm::kSmplx) {
      frames = motion::feature_frame_count(static_cast<int>(s.smplx.frames.size()));
      eb.resize(static_cast<size_t>(frames) * 260);
      eh.resize(static_cast<size_t>(frames) * 180);
      ef.resize(static_cast<size_t>(frames) * 56);
      ASSERT_TRUE(
          motion::encode_features(s.smplx.view(), skeleton, {}, eb.data(), eh.data(), ef.data())
              .is_ok());
      EXPECT_EQ(v.motion_frames, static_cast<int>(s.smplx.frames.size()));
    } else {
      frames = s.num_body_frames;
      eb = s.body_features;
    }
    ASSERT_EQ(v.num_frames, frames);
    const struct {
      bool present;
      const float* rows;
      const std::vector<float>* expected;
      StatsAccumulator* stats;
    } blocks[] = {{s.modalities.body, v.body, &eb, &body},
                  {s.modalities.hand, v.hand, &eh, &hand},
                  {s.modalities.face, v.face, &ef, &face}};
    for (const auto& b : blocks) {
      if (!b.present) {
        EXPECT_EQ(b.rows, nullptr) << s.id;
        continue;
      }
      ASSERT_NE(b.rows, nullptr) << s.id;
      EXPECT_EQ(std::memcmp(b.rows, b.expected->data(), b.expected->size() * sizeof(float)), 0)
          << s.id;
      if (v.split == Split::kTrain) b.stats->add(b.expected->data(), frames);
    }
  }
  const ModalityStats expected[3] = {body.finish(), hand.finish(), face.finish()};
  const ModalityStats* got[3] = {&d.stats().body, &d.stats().hand, &d.stats().face};
  for (int m = 0; m < 3; ++m) {
    if (expected[m].frames == 0) continue;  // no train frame: the writer used all frames
    EXPECT_EQ(got[m]->frames, expected[m].frames);
    for (size_t k = 0; k < expected[m].mean.size(); ++k) {
      EXPECT_NEAR(got[m]->mean[k], expected[m].mean[k], 1e-5f);
      EXPECT_NEAR(got[m]->std[k], expected[m].std[k], 1e-5f);
    }
  }
  EXPECT_GT(d.stats().body.frames, 0u);
}

TEST(PackedDataset, SameSamplesAndSeedGiveTheSameBytes) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::vector<MotionSample> samples = source_samples(skeleton);
  ASSERT_TRUE(write_packed(dir.file("a"), samples, skeleton, 9).is_ok());
  ASSERT_TRUE(write_packed(dir.file("b"), samples, skeleton, 9).is_ok());
  std::ifstream a(dir.file("a"), std::ios::binary), b(dir.file("b"), std::ios::binary);
  const std::string ba((std::istreambuf_iterator<char>(a)), {});
  const std::string bb((std::istreambuf_iterator<char>(b)), {});
  EXPECT_EQ(ba, bb);
}

TEST(PackedDataset, HumanMl3dMirrorsShareTheirOriginalsSplit) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const MotionSample base = source_samples(skeleton).back();  // a HumanML3D body sample
  std::vector<MotionSample> samples;
  for (int i = 0; i < 20; ++i) {
    MotionSample a = base;
    a.split = Split::kUnassigned;
    a.id = "0000" + std::to_string(10 + i);
    MotionSample m = a;
    m.id = "M" + a.id;
    m.mirrored = true;
    samples.push_back(a);
    samples.push_back(m);
  }
  ASSERT_TRUE(write_packed(dir.file("h"), samples, skeleton, 3).is_ok());
  Result<PackedDataset> d = PackedDataset::open(dir.file("h"));
  ASSERT_TRUE(d.ok());
  int train = 0;
  for (size_t i = 0; i < samples.size(); i += 2) {
    EXPECT_EQ(d->sample(i).split, d->sample(i + 1).split) << samples[i].id;
    train += d->sample(i).split == Split::kTrain;
  }
  EXPECT_EQ(train, 16);  // 80 % of the 20 motions
}

std::vector<std::uint8_t> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), {});
}

template <typename T>
void poke(std::vector<std::uint8_t>* bytes, std::size_t offset, T value) {
  std::memcpy(bytes->data() + offset, &value, sizeof(T));
}

PackedHeader header_of(const std::vector<std::uint8_t>& bytes) {
  PackedHeader h;
  std::memcpy(&h, bytes.data(), sizeof(h));
  return h;
}

TEST(PackedDataset, CorruptFileIsRejectedWithTheFieldNamed) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  std::vector<MotionSample> samples = source_samples(skeleton);
  samples.resize(2);  // sample 1 has labels
  ASSERT_TRUE(write_packed(dir.file("ok"), samples, skeleton, 1).is_ok());
  const std::vector<std::uint8_t> good = read_bytes(dir.file("ok"));
  ASSERT_TRUE(verify_packed_bytes(good.data(), good.size()).is_ok());
  const PackedHeader h = header_of(good);
  const std::size_t index = h.sections[kSectionIndex].offset;
  const std::size_t record1 = index + sizeof(PackedIndexRecord);
  const std::size_t label0 = h.sections[kSectionLabels].offset;

  struct Case {
    const char* what;
    std::function<void(std::vector<std::uint8_t>*)> corrupt;
    const char* field;
    StatusCode code;
  };
  const Case cases[] = {
      {"magic", [](auto* b) { (*b)[0] = 'X'; }, "header.magic", StatusCode::kInvalidFile},
      {"version 1 (no label intensity)", [](auto* b) { poke<std::uint32_t>(b, 8, 1); },
       "header.version 1", StatusCode::kUnsupportedVersion},
      {"future version", [](auto* b) { poke<std::uint32_t>(b, 8, 3); }, "header.version 3",
       StatusCode::kUnsupportedVersion},
      {"truncated", [](auto* b) { b->resize(b->size() - 4); }, "file_size",
       StatusCode::kInvalidFile},
      {"short", [](auto* b) { b->resize(100); }, "header", StatusCode::kInvalidFile},
      {"header bit flip", [](auto* b) { (*b)[offsetof(PackedHeader, num_samples)] ^= 1; },
       "header_crc32", StatusCode::kInvalidFile},
      {"body_row past the block", [&](auto* b) { poke<std::uint64_t>(b, record1, 1000000); },
       "sample[1].body_row", StatusCode::kInvalidFile},
      {"mask without rows",
       [&](auto* b) { (*b)[record1 + offsetof(PackedIndexRecord, modalities)] = 7; },
       "sample[1].hand_row", StatusCode::kInvalidFile},
      {"strings outside",
       [&](auto* b) {
         poke<std::uint64_t>(b, record1 + offsetof(PackedIndexRecord, strings_offset), 1u << 30);
       },
       "sample[1].strings_offset", StatusCode::kInvalidFile},
      {"text count",
       [&](auto* b) { poke<std::uint32_t>(b, index + offsetof(PackedIndexRecord, num_texts), 5); },
       "sample[0].strings_size", StatusCode::kInvalidFile},
      {"label past the motion",
       [&](auto* b) {
         poke<std::uint32_t>(b, label0 + offsetof(PackedLabelRecord, end_frame), 99);
       },
       "sample[1].label[0]", StatusCode::kInvalidFile},
      {"label intensity above 1",
       [&](auto* b) {
         poke<float>(b, label0 + sizeof(PackedLabelRecord) + offsetof(PackedLabelRecord, intensity),
                     1.5f);
       },
       "sample[1].label[1].intensity", StatusCode::kInvalidFile},
      {"split", [&](auto* b) { (*b)[index + offsetof(PackedIndexRecord, split)] = 9; },
       "sample[0].split", StatusCode::kInvalidFile},
  };
  for (const Case& c : cases) {
    std::vector<std::uint8_t> bytes = good;
    c.corrupt(&bytes);
    const Status s = verify_packed_bytes(bytes.data(), bytes.size());
    ASSERT_FALSE(s.is_ok()) << c.what;
    EXPECT_EQ(s.code(), c.code) << c.what << ": " << s.message();
    EXPECT_NE(std::string(s.message()).find(c.field), std::string::npos)
        << c.what << ": " << s.message();
  }
  // Through open(): the path is named too.
  std::vector<std::uint8_t> bad = good;
  bad[0] = 'X';
  {
    std::ofstream out(dir.file("bad"), std::ios::binary);
    out.write(reinterpret_cast<const char*>(bad.data()), static_cast<std::streamsize>(bad.size()));
  }
  Result<PackedDataset> opened = PackedDataset::open(dir.file("bad"));
  ASSERT_FALSE(opened.ok());
  EXPECT_NE(std::string(opened.status().message()).find(dir.file("bad")), std::string::npos);
}

TEST(PackedDatasetWriter, ReplacesAtomicallyAndLeavesNoTempFiles) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::vector<MotionSample> samples = source_samples(skeleton);
  const std::string path = dir.file("out.t2mxdata");
  ASSERT_TRUE(write_packed(path, samples, skeleton, 1).is_ok());
  const std::vector<std::uint8_t> first = read_bytes(path);
  {
    // An unfinished writer (e.g. the import failed) leaves the old file as it was.
    Result<std::unique_ptr<PackedDatasetWriter>> writer =
        PackedDatasetWriter::create(path, &skeleton);
    ASSERT_TRUE(writer.ok());
    ASSERT_TRUE(writer.value()->add(samples[0]).is_ok());
  }
  EXPECT_EQ(read_bytes(path), first);
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_EQ(entry.path().filename(), "out.t2mxdata");
  }
  EXPECT_EQ(files, 1u);
}

TEST(PackedDatasetWriter, InvalidSampleIsRefusedWithItsId) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  Result<std::unique_ptr<PackedDatasetWriter>> writer =
      PackedDatasetWriter::create(dir.file("x"), &skeleton);
  ASSERT_TRUE(writer.ok());
  MotionSample s = source_samples(skeleton)[0];
  s.smplx.fps = 60.0f;
  const Status st = writer.value()->add(s);
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(std::string(st.message()).find("whole_0"), std::string::npos) << st.message();
  EXPECT_NE(std::string(st.message()).find("fps"), std::string::npos) << st.message();
  EXPECT_EQ(writer.value()->num_samples(), 0u);
}

// The motion a sample's features describe, encoded again, gives those features back: what
// `data export` writes is what the model trains on.
TEST(PackedSampleMotion, ExportedMotionEncodesBackToThePackedFeatures) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::string path = dir.file("export.t2mxdata");
  ASSERT_TRUE(write_packed(path, source_samples(skeleton), skeleton, 5).is_ok());
  Result<PackedDataset> d = PackedDataset::open(path);
  ASSERT_TRUE(d.ok());
  for (std::size_t index : {std::size_t{0}, std::size_t{3}}) {  // whole body; body + hands
    SCOPED_TRACE(index);
    const PackedSampleView v = d->sample(index);
    Result<motion::SmplxSequence> motion = sample_motion(d.value(), index, skeleton);
    ASSERT_TRUE(motion.ok()) << motion.status().message();
    ASSERT_EQ(static_cast<int>(motion->frames.size()), v.num_frames);
    const int rows = motion::feature_frame_count(v.num_frames);
    std::vector<float> body(static_cast<std::size_t>(rows) * 260), hand(rows * 180),
        face(rows * 56);
    motion::FeatureEncoderOptions options;
    options.floor = motion::FloorMode::kWorldZero;  // the decoded motion stands on y = 0
    ASSERT_TRUE(motion::encode_features(motion->view(), skeleton, options, body.data(), hand.data(),
                                        face.data())
                    .is_ok());
    float worst = 0.0f;
    for (int r = 0; r < rows; ++r) {
      // Positions and rotations of the body (velocities and contacts are their differences).
      for (int c = 4; c < 67; ++c) {
        worst = std::max(worst, std::abs(body[r * 260 + c] - v.body[r * 260 + c]));
      }
      for (int c = 130; c < 256; ++c) {
        worst = std::max(worst, std::abs(body[r * 260 + c] - v.body[r * 260 + c]));
      }
      if (v.hand != nullptr) {
        for (int c = 0; c < 180; ++c) {
          worst = std::max(worst, std::abs(hand[r * 180 + c] - v.hand[r * 180 + c]));
        }
      }
      if (v.face != nullptr) {
        for (int c = 0; c < 56; ++c) {
          worst = std::max(worst, std::abs(face[r * 56 + c] - v.face[r * 56 + c]));
        }
      }
    }
    EXPECT_LT(worst, 1e-3f);
  }
}

TEST(PackedSampleMotion, FaceOnlySampleStandsStillInTheRestPoseWithItsFace) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::string path = dir.file("face.t2mxdata");
  ASSERT_TRUE(write_packed(path, source_samples(skeleton), skeleton, 5).is_ok());
  Result<PackedDataset> d = PackedDataset::open(path);
  ASSERT_TRUE(d.ok());
  const std::size_t face_index = 6;  // "baum/s01"
  const PackedSampleView v = d->sample(face_index);
  ASSERT_EQ(v.body, nullptr);
  Result<motion::SmplxSequence> motion = sample_motion(d.value(), face_index, skeleton);
  ASSERT_TRUE(motion.ok()) << motion.status().message();
  ASSERT_EQ(static_cast<int>(motion->frames.size()), v.num_frames);
  for (int f = 0; f < v.num_frames; ++f) {
    const motion::SmplxFrame& frame = motion->frames[f];
    for (int j = 0; j < motion::kBodyPoseJoints; ++j) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(frame.body_pose[j][k], 0.0f, 1e-4f);
    }
    EXPECT_NEAR(frame.translation[0], motion->frames[0].translation[0], 1e-5f);
    // The expression is the face rows' (after the jaw's 6D).
    for (int k = 0; k < 50; ++k) EXPECT_NEAR(frame.expression[k], v.face[f * 56 + 6 + k], 1e-6f);
  }
}

TEST(PackedSampleMotion, SampleIsFoundByCaptionAndDescribedAsJson) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::string path = dir.file("find.t2mxdata");
  ASSERT_TRUE(write_packed(path, source_samples(skeleton), skeleton, 5).is_ok());
  Result<PackedDataset> d = PackedDataset::open(path);
  ASSERT_TRUE(d.ok());
  Result<std::size_t> man = find_sample_by_text(d.value(), "A MAN walks");
  ASSERT_TRUE(man.ok());
  EXPECT_EQ(d->sample(man.value()).id, "000001");
  Result<std::size_t> second = find_sample_by_text(d.value(), "second description");
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(second.value(), 0u);  // the first sample that has it
  Result<std::size_t> zebra = find_sample_by_text(d.value(), "zebra");
  ASSERT_EQ(zebra.status().code(), StatusCode::kNotFound);
  EXPECT_NE(std::string(zebra.status().message()).find("zebra"), std::string::npos);

  const std::string json = sample_json(d.value(), 1);
  for (const char* expected :
       {"\"index\": 1", "\"id\": \"whole_1\"", "\"modalities\": [\"body\", \"face\"]",
        "\"texts\": [\"text 1\", \"a second description\"]",
        "{\"track\": \"body_action\", \"label\": \"walk\", \"begin_frame\": 0, \"end_frame\": 5",
        "\"intensity\": 0.3750", "\"quality\": \"lower\""}) {
    EXPECT_NE(json.find(expected), std::string::npos) << expected << " in " << json;
  }
  EXPECT_EQ(sample_motion(d.value(), 99, skeleton).status().code(), StatusCode::kOutOfRange);
  EXPECT_EQ(json_string("say \"hi\"\n"), "\"say \\\"hi\\\"\\u000a\"");
}

}  // namespace
}  // namespace t2mx::data
