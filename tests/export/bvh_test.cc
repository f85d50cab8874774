// BVH: what the writer makes reads back equal (hierarchy, offsets, channels, values to the
// printed precision, rotations and root positions); the reader composes any channel order;
// malformed files are refused with the line and token at fault.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "runtime/export/bvh.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/motion_limits.h"
#include "runtime/motion/rotation.h"
#include "runtime/motion/skeleton.h"
#include "tests/export/fixtures.h"
#include "tests/export/host_programs.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/fifo_input.h"
#include "tests/support/scratch_files.h"

namespace t2mx::exporter {
namespace {

TEST(Bvh, WrittenFileReadsBackWithTheSameHierarchyChannelsAndValues) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, 4);
  auto made = make_bvh_motion(skeleton, animation);
  ASSERT_TRUE(made.ok()) << made.status().message();
  std::string path = test_support::scratch_path("motion.bvh");
  ASSERT_TRUE(write_bvh_file(path.c_str(), *made).is_ok());
  auto back = read_bvh_file(path.c_str());
  ASSERT_TRUE(back.ok()) << back.status().message();

  ASSERT_EQ(back->joints.size(), 55u);
  EXPECT_EQ(back->num_frames, 4);
  EXPECT_NEAR(back->frame_time, 1.0 / 30.0, 1e-9);
  for (std::size_t j = 0; j < 55; ++j) {
    const BvhJoint& a = made->joints[j];
    const BvhJoint& b = back->joints[j];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.parent, b.parent);
    EXPECT_EQ(a.channels, b.channels);
    EXPECT_EQ(a.has_end_site, b.has_end_site);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.offset[k], b.offset[k], 5e-7);
      EXPECT_NEAR(a.end_site[k], b.end_site[k], 5e-7);
    }
    // Offsets are the rest pose: joint minus parent, in metres.
    int sj = motion::find_joint(a.name.c_str());
    ASSERT_GE(sj, 0);
    int sp = motion::kSmplxParents[sj];
    for (std::size_t k = 0; k < 3; ++k) {
      float expected = skeleton.rest_positions[static_cast<std::size_t>(sj)][k] -
                       (sp < 0 ? 0.0f : skeleton.rest_positions[static_cast<std::size_t>(sp)][k]);
      EXPECT_NEAR(b.offset[k], expected, 1e-6);
    }
  }
  EXPECT_EQ(back->joints[0].channels.size(), 6u);
  EXPECT_EQ(back->channel_count(), 3 + 55 * 3);
  ASSERT_EQ(back->values.size(), made->values.size());
  for (std::size_t i = 0; i < made->values.size(); ++i) {
    ASSERT_NEAR(back->values[i], made->values[i], 0.5e-6 + 1e-9) << "value " << i;
  }
  // Printing what was read gives the same text: nothing is lost below the precision.
  EXPECT_EQ(serialize_bvh(*back), serialize_bvh(*made));
}

TEST(Bvh, ReadRotationsAndRootPositionsEqualTheAnimation) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, 3);
  auto made = make_bvh_motion(skeleton, animation);
  ASSERT_TRUE(made.ok());
  std::string text = serialize_bvh(*made);
  auto back = parse_bvh(text.data(), text.size(), "m.bvh");
  ASSERT_TRUE(back.ok()) << back.status().message();
  for (int f = 0; f < 3; ++f) {
    for (int sj = 0; sj < 55; ++sj) {
      int bj = back->find_joint(motion::kSmplxJointNames[sj]);
      ASSERT_GE(bj, 0);
      float r[9];
      bvh_local_rotation(*back, f, bj, r);
      const float* expected =
          &animation
               .local_rotations[(static_cast<std::size_t>(f) * 55 + static_cast<std::size_t>(sj)) *
                                9];
      EXPECT_LT(motion::rotation_angle_between(r, expected), 2e-4f)
          << "frame " << f << " joint " << sj;
    }
    float t[3];
    bvh_local_translation(*back, f, 0, t);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(t[k],
                  skeleton.rest_positions[0][k] +
                      animation.root_translations[static_cast<std::size_t>(f) * 3 + k],
                  1e-5);
    }
  }
}

TEST(Bvh, CentimetreOptionScalesOffsetsAndPositionsOnly) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, 1);
  auto m = make_bvh_motion(skeleton, animation);
  auto cm = make_bvh_motion(skeleton, animation, BvhWriteOptions{100.0f, 6});
  ASSERT_TRUE(m.ok() && cm.ok());
  EXPECT_NEAR(cm->joints[1].offset[1], 100.0f * m->joints[1].offset[1], 1e-4);
  EXPECT_NEAR(cm->values[1], 100.0 * m->values[1], 1e-4);
  EXPECT_DOUBLE_EQ(cm->values[5], m->values[5]);  // degrees do not scale
}

TEST(Bvh, ReaderComposesAnyChannelOrderAndPositionChannelsReplaceTheOffset) {
  const std::string text =
      "HIERARCHY\r\nROOT Hips\r\n{\r\n  OFFSET 1 2 3\r\n  CHANNELS 6 Xposition Yposition Zposition "
      "Xrotation Yrotation Zrotation\r\n  JOINT Spine\r\n  {\r\n    OFFSET 0 10 0\r\n    "
      "CHANNELS 3 Yrotation Xrotation Zrotation\r\n    End Site\r\n    {\r\n      OFFSET 0 5 "
      "0\r\n    }\r\n  }\r\n}\r\nMOTION\r\nFrames: 1\r\nFrame Time: 0.0333333\r\n"
      "5 6 7 30 40 50 10 20 30\r\n";
  auto m = parse_bvh(text.data(), text.size(), "mixamo.bvh");
  ASSERT_TRUE(m.ok()) << m.status().message();
  ASSERT_EQ(m->joints.size(), 2u);
  EXPECT_EQ(m->joints[1].parent, 0);
  EXPECT_TRUE(m->joints[1].has_end_site);
  EXPECT_FLOAT_EQ(m->joints[1].end_site[1], 5.0f);
  auto axis = [](int k, float degrees, float out[9]) {
    float aa[3] = {0, 0, 0};
    aa[k] = degrees * static_cast<float>(M_PI / 180.0);
    motion::axis_angle_to_matrix(aa, out);
  };
  float rx[9], ry[9], rz[9], t1[9], expected[9], r[9];
  // Root: X then Y then Z listed -> R = Rx Ry Rz.
  axis(0, 30, rx);
  axis(1, 40, ry);
  axis(2, 50, rz);
  motion::multiply(rx, ry, t1);
  motion::multiply(t1, rz, expected);
  bvh_local_rotation(*m, 0, 0, r);
  EXPECT_LT(motion::rotation_angle_between(r, expected), 1e-5f);
  // Spine: Y X Z -> R = Ry Rx Rz.
  axis(1, 10, ry);
  axis(0, 20, rx);
  axis(2, 30, rz);
  motion::multiply(ry, rx, t1);
  motion::multiply(t1, rz, expected);
  bvh_local_rotation(*m, 0, 1, r);
  EXPECT_LT(motion::rotation_angle_between(r, expected), 1e-5f);
  float t[3];
  bvh_local_translation(*m, 0, 0, t);
  EXPECT_EQ(t[0], 5.0f);
  EXPECT_EQ(t[1], 6.0f);
  EXPECT_EQ(t[2], 7.0f);
  bvh_local_translation(*m, 0, 1, t);
  EXPECT_EQ(t[1], 10.0f);
}

TEST(Bvh, MalformedFilesAreRejectedWithLineAndToken) {
  const std::string head =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Zrotation\n}\n";
  struct Case {
    const char* name;
    std::string text;
    const char* expected;
  };
  const Case cases[] = {
      {"no hierarchy", "ROOT Hips", "line 1 at 'ROOT': expected 'HIERARCHY'"},
      {"bad channel",
       "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 2 Xrotation Wrotation\n}\n",
       "line 5 at 'Wrotation': not a channel name"},
      {"bad offset", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 zero 0\n",
       "line 4 at 'zero': OFFSET is not a number"},
      {"unbalanced", "HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\nMOTION\n",
       "expected JOINT, End Site or '}'"},
      {"missing frames", head + "MOTION\nFrame Time: 0.1\n", "expected 'Frames:'"},
      {"truncated values", head + "MOTION\nFrames: 2\nFrame Time: 0.1\n1 2 3\n4 5\n",
       "MOTION holds 5 values, Frames 2 x 3 channels need 6 (truncated)"},
      {"bad value", head + "MOTION\nFrames: 1\nFrame Time: 0.1\n1 x 3\n",
       "line 10 at 'x': a frame value is not a number"},
      {"zero frame time", head + "MOTION\nFrames: 1\nFrame Time: 0\n1 2 3\n",
       "Frame Time is not positive"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    auto r = parse_bvh(c.text.data(), c.text.size(), "bad.bvh");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(std::string(r.status().message()).find(c.expected), std::string::npos)
        << r.status().message();
    EXPECT_NE(std::string(r.status().message()).find("bad.bvh"), std::string::npos);
  }
}

TEST(Bvh, BinaryJunkIsShownEscapedInTheMessage) {
  static const char kNpyStart[] = "\x93NUMPY\x01\x00v\x00{'descr': '<f4'}";
  const std::string npy(kNpyStart, sizeof(kNpyStart) - 1);
  auto r = parse_bvh(npy.data(), npy.size(), "motion.npy");
  ASSERT_FALSE(r.ok());
  const std::string message = r.status().message();
  EXPECT_NE(message.find("line 1 at '\\x93NUMPY\\x01\\x00v\\x00{'"), std::string::npos) << message;
  for (unsigned char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;
}

TEST(Bvh, EveryTruncationIsAnErrorNeverACrash) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  auto made = make_bvh_motion(skeleton, testing::random_animation(skeleton, 2));
  ASSERT_TRUE(made.ok());
  std::string text = serialize_bvh(*made, 3);
  int ok = 0;
  const std::size_t step = text.size() / 150 + 1;  // ~150 cuts, cheap under QEMU too
  for (std::size_t cut = 0; cut < text.size(); cut += step) {
    auto r = parse_bvh(text.data(), cut, "cut.bvh");
    ok += r.ok();
  }
  // Cutting inside the last value still parses (a shorter number); anything earlier cannot.
  EXPECT_LE(ok, 2);
}

// A hierarchy of one root with `channels` rotation channels, then `frames` frames.
std::string one_joint_bvh(const std::string& frames, const std::string& frame_time,
                          int channels = 3) {
  std::string text = "HIERARCHY\nROOT pelvis\n{\n OFFSET 0 0 0\n CHANNELS " +
                     std::to_string(channels) + (channels ? " Zrotation Xrotation Yrotation" : "") +
                     "\n}\nMOTION\nFrames: " + frames + "\nFrame Time: " + frame_time + "\n";
  return text;
}

// Found by adversarial testing: `Frame Time: 1000000` (1e-6 fps) made resampling to 30 fps ask
// for 30 million frames per frame; a huge Frames with no channels asked for memory the file
// never held.
TEST(Bvh, FrameCountsAndRatesOutsideTheLimitsAreRefused) {
  auto parse = [](const std::string& text) { return parse_bvh(text.data(), text.size(), "m.bvh"); };
  Result<BvhMotion> many = parse(one_joint_bvh("300000", "0.0333"));
  ASSERT_FALSE(many.ok());
  EXPECT_NE(std::string(many.status().message())
                .find("line 8 at '300000': Frames 300000 is more than the 262144"),
            std::string::npos)
      << many.status().message();
  Result<BvhMotion> still = parse(one_joint_bvh("200000", "0.0333", 0));
  ASSERT_FALSE(still.ok());
  EXPECT_NE(std::string(still.status().message()).find("no joint has a channel"), std::string::npos)
      << still.status().message();

  // The minimised file of the report: SMPL-X joint names, two frames, Frame Time 1e6.
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  auto made = make_bvh_motion(skeleton, testing::random_animation(skeleton, 2));
  ASSERT_TRUE(made.ok());
  made->frame_time = 1000000.0;
  const std::string slow = serialize_bvh(*made, 3);
  Result<BvhMotion> parsed = parse_bvh(slow.data(), slow.size(), "slow.bvh");
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  Result<motion::SmplxSequence> sequence = smplx_from_bvh(*parsed, 1.0f, "slow.bvh");
  ASSERT_FALSE(sequence.ok());
  EXPECT_NE(
      std::string(sequence.status().message())
          .find("slow.bvh: Frame Time 1e+06 s is 1e-06 fps, expected a frame rate in [1, 1000]"),
      std::string::npos)
      << sequence.status().message();
}

TEST(Bvh, MoreJointsThanTheLimitAreRefused) {
  std::string text = "HIERARCHY\nROOT j0\n{\n OFFSET 0 0 0\n";
  for (std::size_t j = 1; j <= kMaxBvhJoints; ++j)
    text += " JOINT j" + std::to_string(j) +
            "\n {\n  OFFSET 0 1 0\n  End Site\n  {\n   OFFSET 0 1 0\n  }\n }\n";
  text += "}\nMOTION\nFrames: 0\nFrame Time: 0.1\n";
  Result<BvhMotion> r = parse_bvh(text.data(), text.size(), "wide.bvh");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(std::string(r.status().message()).find("more than 1024 joints"), std::string::npos)
      << r.status().message();
}

// Found by adversarial testing: parsing took about 33 times the file's size (a std::string per
// token). Now everything the parser allocates, summed, stays under 4 times the file: one double
// per value of at least 2 bytes of text, plus the joints.
TEST(Bvh, ParsingAllocatesLessThanFourTimesTheFile) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  auto made = make_bvh_motion(skeleton, testing::random_animation(skeleton, 400));
  ASSERT_TRUE(made.ok());
  for (double& v : made->values) v = 0.0;  // the shortest values ("0"): the worst case per byte
  const std::string text = serialize_bvh(*made, 0);
  ASSERT_GT(text.size(), 100000u);
  std::size_t allocated = 0;
  {
    const test_support::AllocationCounter counter;
    Result<BvhMotion> r = parse_bvh(text.data(), text.size(), "big.bvh");
    allocated = counter.bytes();
    ASSERT_TRUE(r.ok()) << r.status().message();
  }
  EXPECT_LT(allocated, 4 * text.size())
      << allocated << " bytes for a " << text.size() << "-byte file";
}

TEST(Bvh, FifoIsRefusedWithoutBlocking) {
  Status s = test_support::read_from_fifo(
      "motion.bvh", [](const std::string& path) { return read_bvh_file(path.c_str()).status(); });
  EXPECT_EQ(s.code(), StatusCode::kInvalidFile) << s.message();
}

TEST(Bvh, InvalidSkeletonIsRefusedNamingTheJoint) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  skeleton.parents[5] = 9;  // later than the joint itself
  ExportAnimation animation = testing::random_animation(testing::smplx_like_skeleton(), 1);
  auto r = make_bvh_motion(skeleton, animation);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(std::string(r.status().message()).find("joint 5 (right_knee): parent 9"),
            std::string::npos)
      << r.status().message();
}

}  // namespace
}  // namespace t2mx::exporter
