// Each dataset reader on small files written in the real format, and the import going on past
// malformed files.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>

#include "runtime/export/motion_export.h"
#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/forward_kinematics.h"
#include "runtime/motion/humanml3d.h"
#include "runtime/motion/resample.h"
#include "runtime/motion/rotation.h"
#include "tests/data/data_fixtures.h"
#include "tests/motion/motion_fixtures.h"
#include "tests/support/fifo_input.h"
#include "training/data/import/dataset_import.h"
#include "training/data/import/source_format.h"
#include "training/data/packed/packed_dataset.h"
#include "training/data/packed/packed_writer.h"
#include "training/data/preprocess/frame_rate.h"
#include "training/data/readers/bvh_reader.h"
#include "training/data/readers/humanml3d_reader.h"
#include "training/data/readers/mixamo_joint_map.h"
#include "training/data/readers/text_file.h"

namespace t2mx::data {
namespace {

using testing::ScratchFolder;

// Eyes are compared only when `eyes` (Motion-X does not store them).
void expect_frames_near(const motion::SmplxFrame& a, const motion::SmplxFrame& b, float tol,
                        int num_expression, bool eyes = true) {
  float pa[motion::kNumJoints][3], pb[motion::kNumJoints][3];
  motion::frame_to_full_pose(a, pa);
  motion::frame_to_full_pose(b, pb);
  for (int j = 0; j < motion::kNumJoints; ++j) {
    if (!eyes && (j == motion::kLeftEyeJoint || j == motion::kRightEyeJoint)) continue;
    float ra[9], rb[9];
    motion::axis_angle_to_matrix(pa[j], ra);
    motion::axis_angle_to_matrix(pb[j], rb);
    ASSERT_LT(motion::rotation_angle_between(ra, rb), tol) << "joint " << j;
  }
  for (int k = 0; k < 3; ++k) ASSERT_NEAR(a.translation[k], b.translation[k], tol);
  for (int e = 0; e < num_expression; ++e) ASSERT_NEAR(a.expression[e], b.expression[e], tol);
}

ReaderContext context_for(const motion::Skeleton* skeleton) {
  ReaderContext c;
  c.canonical = skeleton;
  c.source = "test";
  return c;
}

std::vector<MotionSample> read_all(const std::string& src, SourceFormat format,
                                   const motion::Skeleton& skeleton) {
  Result<SourceScan> scan = scan_source(src, format);
  EXPECT_TRUE(scan.ok()) << scan.status().message();
  std::vector<MotionSample> out;
  if (!scan.ok()) return out;
  for (const SourceItem& item : scan->items) {
    const Status s = read_source_item(scan.value(), item, context_for(&skeleton), &out);
    EXPECT_TRUE(s.is_ok()) << s.message();
  }
  return out;
}

TEST(MotionXReader, ReadsBackParametersAndTextAndAllModalities) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(40, 30.0f, 3);
  testing::write_motionx_npy(dir.file("idea400/clip_a.npy"), motion);
  testing::write_text(dir.file("idea400/clip_a.txt"), "a person waves#the left hand\n\nsecond\n");
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAuto, skeleton);
  ASSERT_EQ(samples.size(), 1u);
  const MotionSample& s = samples[0];
  EXPECT_EQ(s.id, "idea400/clip_a");
  EXPECT_EQ(s.texts, (std::vector<std::string>{"a person waves", "second"}));
  EXPECT_EQ(s.modalities, (ModalitySet{true, true, true}));
  ASSERT_EQ(s.smplx.frames.size(), motion.frames.size());
  EXPECT_EQ(s.smplx.fps, 30.0f);
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    expect_frames_near(s.smplx.frames[f], motion.frames[f], 1e-6f, 50, /*eyes=*/false);
  }
}

TEST(MotionXReader, FindsTextInTheParallelTextsTree) {
  ScratchFolder dir;
  testing::write_motionx_npy(dir.file("motion_data/smplx_322/idea400/x.npy"),
                             testing::whole_body_motion(10, 30.0f, 1));
  testing::write_text(dir.file("texts/semantic_labels/idea400/x.txt"), "jumping jacks\n");
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAuto, skeleton);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_EQ(samples[0].texts, std::vector<std::string>{"jumping jacks"});
}

TEST(AmassReader, TurnsZUpToYUpAndResamplesTo30Fps) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(61, 60.0f, 5);
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  testing::write_amass_npz(dir.file("cmu/01_01_poses.npz"), motion, skeleton.rest_joints[0]);
  std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAmass, skeleton);
  ASSERT_EQ(samples.size(), 1u);
  MotionSample& s = samples[0];
  EXPECT_EQ(s.smplx.fps, 60.0f);
  ASSERT_EQ(s.smplx.frames.size(), 61u);
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    expect_frames_near(s.smplx.frames[f], motion.frames[f], 2e-5f, 0);
  }
  ASSERT_TRUE(resample_sample_to_30fps(&s).is_ok());
  ASSERT_EQ(s.smplx.frames.size(), 31u);  // [0, 1 s] at 30 fps
  // Frame k at 30 fps is frame 2k at 60 fps.
  for (size_t k = 0; k < s.smplx.frames.size(); ++k) {
    expect_frames_near(s.smplx.frames[k], motion.frames[2 * k], 2e-5f, 0);
  }
}

TEST(AmassReader, AcceptsSmplhPosesAndTheMocapFrameRateSpelling) {
  ScratchFolder dir;
  const int t = 12;
  std::vector<float> poses(static_cast<size_t>(t) * 156, 0.0f);
  for (int f = 0; f < t; ++f) poses[156 * f + 66] = 0.05f * f;  // left index1, x
  exporter::NpzArchive npz;
  npz.set("poses", exporter::make_float32_array({t, 156}, poses));
  npz.set("trans", exporter::make_float32_array({t, 3}, std::vector<float>(3 * t, 0.0f)));
  npz.set("mocap_frame_rate", exporter::make_float64_scalar(120.0));
  const std::string path = dir.file("grab/s1.npz");
  ASSERT_TRUE(
      exporter::write_npz_file(path.c_str(), npz, exporter::NpzCompression::kStored).is_ok());
  std::vector<MotionSample> out;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  ASSERT_TRUE(read_source_item(scan_source(path, SourceFormat::kAuto).value(),
                               {path, "s1", SourceFormat::kAuto}, context_for(&skeleton), &out)
                  .is_ok());
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].smplx.fps, 120.0f);
  EXPECT_FLOAT_EQ(out[0].smplx.frames[11].left_hand_pose[0][0], 0.55f);
  EXPECT_EQ(out[0].smplx.frames[11].jaw_pose[0], 0.0f);
  EXPECT_EQ(out[0].modalities, (ModalitySet{true, true, false}));
}

TEST(AmassReader, SplitKeysWithoutPosesReadAsThePosesForm) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(20, 30.0f, 6);
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const std::string full_path = dir.file("full/a.npz");
  testing::write_amass_npz(full_path, motion, skeleton.rest_joints[0]);
  Result<exporter::NpzArchive> full = exporter::read_npz_file(full_path.c_str());
  ASSERT_TRUE(full.ok());
  ASSERT_NE(full->find("root_orient"), nullptr);
  exporter::NpzArchive split;
  for (const exporter::NpzEntry& e : full->entries) {
    if (e.name != "poses") split.set(e.name, e.array);
  }
  const std::string split_path = dir.file("split/a.npz");
  ASSERT_TRUE(exporter::write_npz_file(split_path.c_str(), split, exporter::NpzCompression::kStored)
                  .is_ok());
  const std::vector<MotionSample> a = read_all(full_path, SourceFormat::kAmass, skeleton);
  const std::vector<MotionSample> b = read_all(split_path, SourceFormat::kAmass, skeleton);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  ASSERT_EQ(b[0].smplx.frames.size(), 20u);
  for (size_t f = 0; f < 20; ++f) {
    expect_frames_near(b[0].smplx.frames[f], a[0].smplx.frames[f], 1e-6f, 0);
    expect_frames_near(b[0].smplx.frames[f], motion.frames[f], 2e-5f, 0);
  }
}

TEST(HumanMl3dReader, CutsSubClipsHonoursSplitsAndMapsToBodyFeatures) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  int frames = 0;
  const std::vector<float> features =
      testing::humanml3d_features(testing::whole_body_motion(61, 20.0f, 9), skeleton, &frames);
  ASSERT_EQ(frames, 60);
  for (const char* name : {"000001", "M000001", "000002"}) {
    ASSERT_TRUE(
        exporter::write_npy_file(dir.file(std::string("new_joint_vecs/") + name + ".npy").c_str(),
                                 exporter::make_float32_array({frames, 263}, features))
            .is_ok());
  }
  testing::write_text(dir.file("texts/000001.txt"),
                      "a man walks forward.#a/DET man/NOUN#0.0#0.0\n"
                      "someone strolls ahead#someone/PRON#0.0#0.0\n"
                      "he turns#he/PRON turn/VERB#1.0#2.5\n");
  testing::write_text(dir.file("texts/M000001.txt"), "a man walks forward.#x#0.0#0.0\n");
  testing::write_text(dir.file("texts/000002.txt"), "too short#x#1.0#1.05\nwhole#x#0#0\n");
  testing::write_text(dir.file("train.txt"), "000001\nM000001\n");
  testing::write_text(dir.file("test.txt"), "000002\n");

  std::vector<std::string> notes;
  Result<SourceScan> scan = scan_source(dir.path(), SourceFormat::kAuto);
  ASSERT_TRUE(scan.ok());
  EXPECT_EQ(scan->format, SourceFormat::kHumanMl3d);
  ReaderContext context = context_for(&skeleton);
  context.notes = &notes;
  // The 30-frame sub-clip is below HumanML3D's 40-frame window: this test keeps everything.
  context.keep_all_humanml3d_clips = true;
  std::vector<MotionSample> samples;
  for (const SourceItem& item : scan->items) {
    ASSERT_TRUE(read_source_item(scan.value(), item, context, &samples).is_ok());
  }
  ASSERT_EQ(samples.size(), 4u);  // 000001 whole + sub-clip, 000002 whole, M000001
  const MotionSample& whole = samples[0];
  EXPECT_EQ(whole.id, "000001");
  EXPECT_EQ(whole.texts,
            (std::vector<std::string>{"a man walks forward.", "someone strolls ahead"}));
  EXPECT_EQ(whole.split, Split::kTrain);
  EXPECT_EQ(whole.form, MotionForm::kHumanMl3dBody);
  EXPECT_EQ(whole.modalities, (ModalitySet{true, false, false}));
  EXPECT_FALSE(whole.mirrored);
  EXPECT_EQ(whole.num_body_frames, motion::humanml3d_body_frames_at_30fps(60));
  std::vector<float> expected(static_cast<size_t>(whole.num_body_frames) * 260);
  ASSERT_TRUE(motion::humanml3d_to_body_features(features.data(), 60, expected.data()).is_ok());
  EXPECT_EQ(whole.body_features, expected);

  const MotionSample& sub = samples[1];
  EXPECT_EQ(sub.id, "000001#1-2.5");
  EXPECT_EQ(sub.texts, std::vector<std::string>{"he turns"});
  EXPECT_EQ(sub.num_body_frames, motion::humanml3d_body_frames_at_30fps(30));  // frames [20, 50)
  std::vector<float> expected_sub(static_cast<size_t>(sub.num_body_frames) * 260);
  ASSERT_TRUE(
      motion::humanml3d_to_body_features(features.data() + 20 * 263, 30, expected_sub.data())
          .is_ok());
  EXPECT_EQ(sub.body_features, expected_sub);

  EXPECT_EQ(samples[2].id, "000002");
  EXPECT_EQ(samples[2].split, Split::kTest);
  EXPECT_EQ(samples[3].id, "M000001");
  EXPECT_TRUE(samples[3].mirrored);
  ASSERT_EQ(notes.size(), 1u);  // 000002's one-frame sub-clip
  EXPECT_NE(notes[0].find("000002.txt"), std::string::npos);
  for (const MotionSample& s : samples) EXPECT_TRUE(validate_sample(s).is_ok()) << s.id;
}

// The ids read from a HumanML3D folder with `keep_all` set or not, and the notes left.
std::vector<std::string> humanml3d_ids(const std::string& root, const motion::Skeleton& skeleton,
                                       bool keep_all, std::vector<std::string>* notes) {
  Result<SourceScan> scan = scan_source(root, SourceFormat::kHumanMl3d);
  EXPECT_TRUE(scan.ok()) << scan.status().message();
  std::vector<std::string> ids;
  if (!scan.ok()) return ids;
  ReaderContext context = context_for(&skeleton);
  context.notes = notes;
  context.keep_all_humanml3d_clips = keep_all;
  std::vector<MotionSample> samples;
  for (const SourceItem& item : scan->items) {
    Status read = read_source_item(scan.value(), item, context, &samples);
    EXPECT_TRUE(read.is_ok()) << read.message();
  }
  for (const MotionSample& s : samples) {
    EXPECT_TRUE(validate_sample(s).is_ok()) << s.id;
    ids.push_back(s.id + ":" + std::to_string(s.num_body_frames));
  }
  return ids;
}

TEST(HumanMl3dReader, DefaultKeepsHumanMl3dsLengthWindowAndEmptyEndZeroSubClips) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const struct {
    const char* name;
    int frames;  // of the 263-dim clip (one less than the motion it is computed from)
  } kClips[] = {{"000001", 60}, {"000002", 30}, {"000003", 200}, {"000004", 199}};
  for (const auto& clip : kClips) {
    int frames = 0;
    const std::vector<float> features = testing::humanml3d_features(
        testing::whole_body_motion(clip.frames + 1, 20.0f, 5), skeleton, &frames);
    ASSERT_EQ(frames, clip.frames);
    ASSERT_TRUE(exporter::write_npy_file(
                    dir.file(std::string("new_joint_vecs/") + clip.name + ".npy").c_str(),
                    exporter::make_float32_array({frames, 263}, features))
                    .is_ok());
  }
  testing::write_text(dir.file("texts/000001.txt"),
                      "whole#x#0.0#0.0\n"
                      "short#x#1.0#2.5\n"        // frames [20, 50): 30
                      "to zero#x#0.5#0.0\n"      // HumanML3D: empty; keep-all: [10, 60)
                      "inside#x#0.5#3.0\n"       // [10, 60): 50
                      "past end#x#0.25#9.0\n");  // HumanML3D clamps to [5, 60); keep-all: out
  testing::write_text(dir.file("texts/000002.txt"), "too short clip#x#0#0\nsub#x#0.1#1.5\n");
  testing::write_text(dir.file("texts/000003.txt"), "too long clip#x#0#0\n");
  testing::write_text(dir.file("texts/000004.txt"), "longest kept#x#0#0\n");
  const auto at30 = [](int frames) {
    return ":" + std::to_string(motion::humanml3d_body_frames_at_30fps(frames));
  };

  std::vector<std::string> notes;
  EXPECT_EQ(humanml3d_ids(dir.path(), skeleton, /*keep_all=*/false, &notes),
            (std::vector<std::string>{"000001" + at30(60), "000001#0.5-3" + at30(50),
                                      "000001#0.25-9" + at30(55), "000004" + at30(199)}));
  // 000001's 30-frame and empty sub-clips, the whole of 000002 and 000003.
  ASSERT_EQ(notes.size(), 4u);
  EXPECT_NE(notes[2].find("000002.npy: 30 frames"), std::string::npos) << notes[2];
  EXPECT_NE(notes[3].find("000003.npy: 200 frames"), std::string::npos) << notes[3];

  notes.clear();
  EXPECT_EQ(humanml3d_ids(dir.path(), skeleton, /*keep_all=*/true, &notes),
            (std::vector<std::string>{"000001" + at30(60), "000001#1-2.5" + at30(30),
                                      "000001#0.5-0" + at30(50), "000001#0.5-3" + at30(50),
                                      "000002" + at30(30), "000002#0.1-1.5" + at30(28),
                                      "000003" + at30(200), "000004" + at30(199)}));
  ASSERT_EQ(notes.size(), 1u);  // the sub-clip past the clip's end
  EXPECT_NE(notes[0].find("[0.25, 9)"), std::string::npos) << notes[0];
}

const char* mixamo_name_of(int smplx_joint) {
  for (int m = 0; m < kNumMixamoJoints; ++m) {
    if (kMixamoJoints[m].smplx_joint == smplx_joint) return kMixamoJoints[m].mixamo_name;
  }
  return "";
}

// World positions of every joint of a BVH frame, by its own hierarchy.
void bvh_world_positions(const exporter::BvhMotion& bvh, int frame,
                         std::vector<std::array<float, 3>>* positions) {
  const size_t n = bvh.joints.size();
  std::vector<std::array<float, 9>> world(n);
  positions->resize(n);
  for (size_t b = 0; b < n; ++b) {
    float local[9];
    float t[3];
    exporter::bvh_local_rotation(bvh, frame, static_cast<int>(b), local);
    exporter::bvh_local_translation(bvh, frame, static_cast<int>(b), t);
    const int p = bvh.joints[b].parent;
    if (p < 0) {
      std::copy(local, local + 9, world[b].begin());
      for (int k = 0; k < 3; ++k) (*positions)[b][k] = t[k];
    } else {
      motion::multiply(world[p].data(), local, world[b].data());
      float d[3];
      motion::rotate(world[p].data(), t, d);
      for (int k = 0; k < 3; ++k) (*positions)[b][k] = (*positions)[p][k] + d[k];
    }
  }
}

TEST(BvhReader, MixamoBonesPointWhereTheBvhBonesPointDespiteHandOffsets) {
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const exporter::BvhMotion bvh = testing::mixamo_bvh(skeleton, 6, 60.0f, 0.4f, 11);
  const std::string path = dir.file("mixamo/wave.bvh");
  ASSERT_TRUE(exporter::write_bvh_file(path.c_str(), bvh).is_ok());
  testing::write_text(dir.file("mixamo/wave.txt"), "a person waves with the right hand\n");
  std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAuto, skeleton);
  ASSERT_EQ(samples.size(), 1u);
  const MotionSample& s = samples[0];
  EXPECT_EQ(s.smplx.fps, 60.0f);
  EXPECT_EQ(s.modalities, (ModalitySet{true, true, false}));
  EXPECT_EQ(s.texts, std::vector<std::string>{"a person waves with the right hand"});
  Result<exporter::BvhMotion> reread = exporter::read_bvh_file(path.c_str());
  ASSERT_TRUE(reread.ok());
  for (int f = 0; f < 6; ++f) {
    std::vector<std::array<float, 3>> bvh_positions;
    bvh_world_positions(reread.value(), f, &bvh_positions);
    float full[motion::kNumJoints][3];
    float local[motion::kNumJoints][9];
    float world[motion::kNumJoints][9];
    float positions[motion::kNumJoints][3];
    motion::frame_to_full_pose(s.smplx.frames[f], full);
    motion::pose_to_local_rotations(full, local);
    motion::forward_kinematics(skeleton, local, s.smplx.frames[f].translation, world, positions);
    for (int i = 0; i < kNumMixamoJoints; ++i) {
      const int j = kMixamoJoints[i].smplx_joint;
      const int c = kMixamoJoints[i].aim_child;
      const int bj = reread->find_joint(std::string("mixamorig:") + kMixamoJoints[i].mixamo_name);
      if (j == 0) {
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(positions[0][k], bvh_positions[bj][k] / 100.0f, 1e-4f);
      }
      if (c < 0) continue;
      const int bc = reread->find_joint(std::string("mixamorig:") + mixamo_name_of(c));
      float ours[3], theirs[3];
      for (int k = 0; k < 3; ++k) {
        ours[k] = positions[c][k] - positions[j][k];
        theirs[k] = bvh_positions[bc][k] - bvh_positions[bj][k];
      }
      const float no = std::sqrt(ours[0] * ours[0] + ours[1] * ours[1] + ours[2] * ours[2]);
      const float nt =
          std::sqrt(theirs[0] * theirs[0] + theirs[1] * theirs[1] + theirs[2] * theirs[2]);
      const float cosine =
          (ours[0] * theirs[0] + ours[1] * theirs[1] + ours[2] * theirs[2]) / (no * nt);
      EXPECT_GT(cosine, 1.0f - 1e-5f) << "frame " << f << " joint " << motion::kSmplxJointNames[j];
    }
  }
}

TEST(SmplxFiles, T2mxNpzAndSmplxNamedBvhFromRuntimeExportAreRead) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(15, 30.0f, 12);
  Result<exporter::NpzArchive> npz = exporter::make_t2mx_motion_npz(motion);
  ASSERT_TRUE(npz.ok());
  ASSERT_TRUE(exporter::write_npz_file(dir.file("own/a.npz").c_str(), npz.value(),
                                       exporter::NpzCompression::kStored)
                  .is_ok());
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  Result<exporter::ExportAnimation> animation = exporter::animation_from_sequence(motion);
  ASSERT_TRUE(animation.ok());
  Result<exporter::BvhMotion> bvh =
      exporter::make_bvh_motion(exporter::skeleton_from_rest(skeleton), animation.value());
  ASSERT_TRUE(bvh.ok());
  ASSERT_TRUE(exporter::write_bvh_file(dir.file("own/b.bvh").c_str(), bvh.value()).is_ok());
  const std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAuto, skeleton);
  ASSERT_EQ(samples.size(), 2u);
  for (const MotionSample& s : samples) {
    EXPECT_EQ(s.modalities.body, true);
    ASSERT_EQ(s.smplx.frames.size(), 15u) << s.id;
    for (size_t f = 0; f < 15; ++f) {
      // The BVH keeps 6 decimals of degrees; the npz is exact.
      expect_frames_near(s.smplx.frames[f], motion.frames[f], s.id == "own/a" ? 1e-6f : 1e-4f,
                         s.id == "own/a" ? 50 : 0);
    }
  }
}

TEST(BvhReader, MissingBodyJointIsNamed) {
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  exporter::BvhMotion bvh = testing::mixamo_bvh(skeleton, 3, 30.0f, 0.0f, 1);
  for (exporter::BvhJoint& j : bvh.joints) {
    if (j.name == "mixamorig:LeftForeArm") j.name = "mixamorig:Elbow";
  }
  motion::SmplxSequence out;
  bool hands = false;
  const Status s = bvh_to_smplx(bvh, skeleton, "x.bvh", &out, &hands);
  ASSERT_FALSE(s.is_ok());
  EXPECT_NE(std::string(s.message()).find("left_elbow"), std::string::npos) << s.message();
}

TEST(FaceReader, ReadsJawExpressionLabelAndText) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(25, 25.0f, 4);
  testing::write_face_npz(dir.file("baum/s01_happy.npz"), motion, "happiness");
  testing::write_face_npz(dir.file("baum/s02.npz"), motion, "surprise");
  testing::write_text(dir.file("baum/s02.txt"), "a surprised face\n");
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  std::vector<MotionSample> samples = read_all(dir.path(), SourceFormat::kAuto, skeleton);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].texts, std::vector<std::string>{"happiness"});
  EXPECT_EQ(samples[1].texts, std::vector<std::string>{"a surprised face"});
  for (MotionSample& s : samples) {
    EXPECT_EQ(s.modalities, (ModalitySet{false, false, true}));
    EXPECT_EQ(s.smplx.fps, 25.0f);
    ASSERT_EQ(s.labels.size(), 1u);
    EXPECT_EQ(s.labels[0].track, LabelTrack::kFaceExpression);
    EXPECT_EQ(s.labels[0].end_frame, 25);
    for (int f = 0; f < 25; ++f) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(s.smplx.frames[f].jaw_pose[k], motion.frames[f].jaw_pose[k]);
      for (int e = 0; e < 50; ++e)
        EXPECT_EQ(s.smplx.frames[f].expression[e], motion.frames[f].expression[e]);
      EXPECT_EQ(s.smplx.frames[f].body_pose[3][0], 0.0f);
    }
    ASSERT_TRUE(resample_sample_to_30fps(&s).is_ok());
    EXPECT_EQ(s.smplx.frames.size(), 29u);  // [0, 24/25 s] at 30 fps
    EXPECT_EQ(s.labels[0].end_frame, 29);   // 25 * 30 / 25 = 30, clamped to the frames
    EXPECT_TRUE(validate_sample(s).is_ok());
  }
}

TEST(DatasetImport, MalformedFilesAreNamedAndSkippedWhileTheRestImport) {
  ScratchFolder dir;
  testing::write_motionx_npy(dir.file("src/good_1.npy"), testing::whole_body_motion(20, 30.0f, 1));
  testing::write_motionx_npy(dir.file("src/good_2.npy"), testing::whole_body_motion(20, 30.0f, 2));
  ASSERT_TRUE(
      exporter::write_npy_file(dir.file("src/narrow.npy").c_str(),
                               exporter::make_float32_array({4, 100}, std::vector<float>(400)))
          .is_ok());
  testing::write_text(dir.file("src/truncated.npz"), "PK\x03\x04 not really a zip");
  testing::write_text(dir.file("src/broken.bvh"), "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n");
  const motion::SmplxSequence face = testing::whole_body_motion(10, 30.0f, 3);
  testing::write_face_npz(dir.file("src/face_ok.npz"), face, "smile");
  {
    exporter::NpzArchive npz;  // face file without fps
    npz.set("jaw_pose", exporter::make_float32_array({2, 3}, std::vector<float>(6)));
    npz.set("expression", exporter::make_float32_array({2, 50}, std::vector<float>(100)));
    ASSERT_TRUE(exporter::write_npz_file(dir.file("src/face_no_fps.npz").c_str(), npz,
                                         exporter::NpzCompression::kStored)
                    .is_ok());
  }
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  ImportOptions options;
  options.canonical = &skeleton;
  ImportReport report;
  const Status s = import_dataset(dir.path() + "/src", dir.file("out.t2mxdata"), options, &report);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(report.files_total, 7u);
  EXPECT_EQ(report.files_read, 3u);
  ASSERT_EQ(report.skipped.size(), 4u);
  const char* expected[][2] = {{"broken.bvh", ""},
                               {"face_no_fps.npz", "'fps'"},
                               {"narrow.npy", "322"},
                               {"truncated.npz", ""}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NE(report.skipped[i].find(expected[i][0]), std::string::npos) << report.skipped[i];
    EXPECT_NE(report.skipped[i].find(expected[i][1]), std::string::npos) << report.skipped[i];
  }
  EXPECT_EQ(report.samples_written, 5u);  // 3 samples, mirrors of the 2 with a body
  EXPECT_EQ(report.mirrors_written, 2u);  // face-only samples are not mirrored
  EXPECT_TRUE(std::filesystem::exists(dir.file("out.t2mxdata")));
}

// Found by adversarial testing: one AMASS file with mocap_frame_rate 1e-6 aborted the whole
// folder's import (the resampled frame count overflowed); now that file is named and skipped.
TEST(DatasetImport, AFileWithAnImpossibleFrameRateIsNamedAndSkipped) {
  ScratchFolder dir;
  const motion::SmplxSequence motion = testing::whole_body_motion(20, 30.0f, 1);
  testing::write_motionx_npy(dir.file("src/good.npy"), motion);
  const float pelvis[3] = {0.0f, 0.9f, 0.0f};
  Result<exporter::NpzArchive> slow = exporter::make_amass_npz(motion, "neutral", pelvis);
  ASSERT_TRUE(slow.ok());
  slow->set("mocap_frame_rate", exporter::make_float64_scalar(1e-6));
  ASSERT_TRUE(exporter::write_npz_file(dir.file("src/slow.npz").c_str(), *slow,
                                       exporter::NpzCompression::kDeflate)
                  .is_ok());
  Result<exporter::NpzArchive> fast = exporter::make_amass_npz(motion, "neutral", pelvis);
  ASSERT_TRUE(fast.ok());
  fast->set("mocap_frame_rate", exporter::make_float64_scalar(1e9));
  ASSERT_TRUE(exporter::write_npz_file(dir.file("src/fast.npz").c_str(), *fast,
                                       exporter::NpzCompression::kDeflate)
                  .is_ok());
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  ImportOptions options;
  options.canonical = &skeleton;
  ImportReport report;
  const Status s = import_dataset(dir.path() + "/src", dir.file("out.t2mxdata"), options, &report);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(report.files_read, 1u);
  ASSERT_EQ(report.skipped.size(), 2u);
  EXPECT_NE(report.skipped[0].find("fast.npz: key 'mocap_frame_rate' is 1e+09, expected a frame "
                                   "rate in [1, 1000]"),
            std::string::npos)
      << report.skipped[0];
  EXPECT_NE(report.skipped[1].find("slow.npz: key 'mocap_frame_rate' is 1e-06"), std::string::npos)
      << report.skipped[1];
}

// Found by adversarial testing: a NUL byte in a caption was imported, then `data stats` refused
// the whole dataset. The caption file is refused where it is read, naming the line.
TEST(DatasetImport, ACaptionWithANulByteIsRefusedNamingTheLine) {
  ScratchFolder dir;
  testing::write_motionx_npy(dir.file("src/walk.npy"), testing::whole_body_motion(20, 30.0f, 1));
  testing::write_text(dir.file("src/walk.txt"), std::string("a person walks\nthen st\0ops\n", 27));
  testing::write_motionx_npy(dir.file("src/wave.npy"), testing::whole_body_motion(20, 30.0f, 2));
  testing::write_text(dir.file("src/wave.txt"), "a person waves\n");
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  ImportOptions options;
  options.canonical = &skeleton;
  ImportReport report;
  const Status s = import_dataset(dir.path() + "/src", dir.file("out.t2mxdata"), options, &report);
  ASSERT_TRUE(s.is_ok()) << s.message();
  EXPECT_EQ(report.files_read, 1u);
  ASSERT_EQ(report.skipped.size(), 1u);
  EXPECT_NE(report.skipped[0].find("walk.txt: line 2 holds a NUL byte"), std::string::npos)
      << report.skipped[0];
  MotionSample sample;
  sample.id = "x";
  sample.source = "y";
  sample.texts = {std::string("a\0b", 3)};
  sample.modalities.face = true;
  sample.smplx = testing::whole_body_motion(4, 30.0f, 1);
  EXPECT_NE(std::string(validate_sample(sample).message()).find("sample.texts[0] holds a NUL byte"),
            std::string::npos);
}

// Found by adversarial testing: `data import X -o X` replaced its own input with the result.
TEST(DatasetImport, AnOutputThatIsAnInputIsRefused) {
  ScratchFolder dir;
  const std::string input = dir.file("src/walk.npy");
  testing::write_motionx_npy(input, testing::whole_body_motion(20, 30.0f, 1));
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  ImportOptions options;
  options.canonical = &skeleton;
  ImportReport report;
  const auto size_before = std::filesystem::file_size(input);
  Status s = import_dataset(input, input, options, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("the output is the input"), std::string::npos)
      << s.message();
  s = import_dataset(dir.path() + "/src", dir.path() + "/src/./walk.npy", options, &report);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(s.message()).find("the output is one of the inputs"), std::string::npos)
      << s.message();
  EXPECT_EQ(std::filesystem::file_size(input), size_before);
}

// Found by adversarial testing: the writer's block files had fixed names (OUT.tmp.body, ...):
// two imports to one output shared them, and a killed import left them behind. The blocks now
// have no name at all and the result is renamed into place.
TEST(DatasetImport, TwoWritersToOneOutputShareNoFileAndLeaveNoneBehind) {
  ScratchFolder dir;
  const std::string out = dir.file("out/data.t2mxdata");
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  Result<std::unique_ptr<PackedDatasetWriter>> a = PackedDatasetWriter::create(out, &skeleton);
  Result<std::unique_ptr<PackedDatasetWriter>> b = PackedDatasetWriter::create(out, &skeleton);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(std::filesystem::is_empty(dir.path() + "/out"));  // nothing with a name yet
  MotionSample sample;
  sample.id = "walk";
  sample.source = "test";
  sample.modalities.body = true;
  sample.smplx = testing::whole_body_motion(10, 30.0f, 1);
  ASSERT_TRUE((*a)->add(sample).is_ok());
  sample.id = "run";
  ASSERT_TRUE((*b)->add(sample).is_ok());
  ASSERT_TRUE((*b)->finish(1).is_ok());
  ASSERT_TRUE((*a)->finish(1).is_ok());
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path() + "/out"))
    names.push_back(e.path().filename().string());
  EXPECT_EQ(names, std::vector<std::string>{"data.t2mxdata"});
  Result<PackedDataset> read = PackedDataset::open(out);
  ASSERT_TRUE(read.ok()) << read.status().message();
  ASSERT_EQ(read->num_samples(), 1u);
  EXPECT_EQ(read->sample(0).id, "walk");  // the writer that finished last
}

TEST(DatasetImport, AFifoAsACaptionFileIsRefusedWithoutBlocking) {
  Status s = test_support::read_from_fifo(
      "caption.txt", [](const std::string& path) { return read_text_lines(path).status(); });
  EXPECT_EQ(s.code(), StatusCode::kInvalidFile) << s.message();
}

}  // namespace
}  // namespace t2mx::data
