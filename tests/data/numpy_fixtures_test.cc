// The readers on files numpy itself wrote (Debian's /usr/bin/python3): AMASS-style archives by
// np.savez and np.savez_compressed with AMASS's own dtypes (float64 arrays, a 0-d frame rate, a
// unicode gender, dmpls), and a Motion-X (T, 322) array by np.save. The other reader tests use
// only our own npz/npy writer, which would hide a mismatch with numpy's zip or header layout.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/motion/rotation.h"
#include "tests/data/data_fixtures.h"
#include "tests/export/host_programs.h"
#include "tests/motion/motion_fixtures.h"
#include "training/data/import/source_format.h"

namespace t2mx::data {
namespace {

using exporter::testing::debian_numpy_available;
using exporter::testing::run_debian_python;
using testing::ScratchFolder;

std::vector<MotionSample> read_file(const std::string& path, SourceFormat format,
                                    const motion::Skeleton& skeleton) {
  Result<SourceScan> scan = scan_source(path, format);
  EXPECT_TRUE(scan.ok()) << scan.status().message();
  std::vector<MotionSample> out;
  if (!scan.ok()) return out;
  ReaderContext context;
  context.canonical = &skeleton;
  context.source = "numpy";
  for (const SourceItem& item : scan->items) {
    const Status s = read_source_item(scan.value(), item, context, &out);
    EXPECT_TRUE(s.is_ok()) << s.message();
  }
  return out;
}

// Joint rotations (by angle), translation and expression of two frames agree within `tol`.
void expect_frame_near(const motion::SmplxFrame& a, const motion::SmplxFrame& b, float tol,
                       bool eyes, int num_expression, size_t frame) {
  float pa[motion::kNumJoints][3], pb[motion::kNumJoints][3];
  motion::frame_to_full_pose(a, pa);
  motion::frame_to_full_pose(b, pb);
  for (int j = 0; j < motion::kNumJoints; ++j) {
    if (!eyes && (j == motion::kLeftEyeJoint || j == motion::kRightEyeJoint)) continue;
    float ra[9], rb[9];
    motion::axis_angle_to_matrix(pa[j], ra);
    motion::axis_angle_to_matrix(pb[j], rb);
    ASSERT_LT(motion::rotation_angle_between(ra, rb), tol) << "frame " << frame << " joint " << j;
  }
  for (int k = 0; k < 3; ++k) ASSERT_NEAR(a.translation[k], b.translation[k], tol) << frame;
  for (int e = 0; e < num_expression; ++e) ASSERT_NEAR(a.expression[e], b.expression[e], tol);
}

TEST(NumpyWrittenFixtures, AmassSavezAndSavezCompressedReadBackTheMotion) {
  if (!debian_numpy_available()) GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const motion::SmplxSequence motion = testing::whole_body_motion(31, 60.0f, 11);
  const std::string ours = dir.file("ours/seed.npz");
  testing::write_amass_npz(ours, motion, skeleton.rest_joints[0]);
  const std::string stored = dir.file("amass/stored_poses.npz");
  const std::string deflated = dir.file("amass/deflated_poses.npz");
  // numpy writes the archive anew in AMASS's own dtypes: AMASS stores float64 poses/trans/betas, a
  // 0-d float64 mocap_framerate, a unicode 0-d gender and dmpls (ignored by us).
  const exporter::testing::CommandResult py = run_debian_python(
      "import numpy as np\n"
      "src = np.load('" +
      ours +
      "')\n"
      "T = src['poses'].shape[0]\n"
      "d = dict(poses=src['poses'].astype(np.float64), trans=src['trans'].astype(np.float64),\n"
      "         betas=np.zeros(16), mocap_framerate=np.array(60.0), gender=np.array('neutral'),\n"
      "         dmpls=np.zeros((T, 8)))\n"
      "np.savez('" +
      stored +
      "', **d)\n"
      "np.savez_compressed('" +
      deflated +
      "', **d)\n"
      "import zipfile\n"
      "kinds = {i.compress_type for i in zipfile.ZipFile('" +
      deflated +
      "').infolist()}\n"
      "assert kinds == {zipfile.ZIP_DEFLATED}, kinds\n");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  for (const std::string& path : {stored, deflated}) {
    SCOPED_TRACE(path);
    const std::vector<MotionSample> samples = read_file(path, SourceFormat::kAmass, skeleton);
    ASSERT_EQ(samples.size(), 1u);
    const MotionSample& s = samples[0];
    EXPECT_EQ(s.smplx.fps, 60.0f);
    EXPECT_TRUE(s.modalities.body);
    ASSERT_EQ(s.smplx.frames.size(), motion.frames.size());
    for (size_t f = 0; f < motion.frames.size(); ++f) {
      expect_frame_near(s.smplx.frames[f], motion.frames[f], 2e-5f, true, 0, f);
    }
  }
}

TEST(NumpyWrittenFixtures, MotionXNpySaveReadsBackTheParameters) {
  if (!debian_numpy_available()) GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  ScratchFolder dir;
  const motion::Skeleton skeleton = motion::testing::make_test_skeleton();
  const motion::SmplxSequence motion = testing::whole_body_motion(20, 30.0f, 4);
  const std::string ours = dir.file("ours/seed.npy");
  testing::write_motionx_npy(ours, motion);
  const std::string path = dir.file("idea400/numpy_clip.npy");
  const exporter::testing::CommandResult py = run_debian_python(
      "import numpy as np\n"
      "src = np.load('" +
      ours +
      "')\n"
      "assert src.shape == (20, 322), src.shape\n"
      "np.save('" +
      path + "', np.array(src, dtype='<f4'))\n");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  const std::vector<MotionSample> samples = read_file(path, SourceFormat::kMotionX, skeleton);
  ASSERT_EQ(samples.size(), 1u);
  const MotionSample& s = samples[0];
  EXPECT_EQ(s.id, "numpy_clip");
  EXPECT_EQ(s.smplx.fps, 30.0f);
  EXPECT_EQ(s.modalities, (ModalitySet{true, true, true}));
  ASSERT_EQ(s.smplx.frames.size(), motion.frames.size());
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    expect_frame_near(s.smplx.frames[f], motion.frames[f], 1e-6f, /*eyes=*/false, 50, f);
  }
}

}  // namespace
}  // namespace t2mx::data
