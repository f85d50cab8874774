// SMPL-X motion files: t2mx / AMASS / Motion-X round trips; numpy (Debian's
// /usr/bin/python3) loads what we write with the right keys, shapes and values; we read
// what numpy writes (AMASS with either frame-rate key, Z up; Motion-X 322); bad files are
// refused naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/rotation.h"
#include "tests/export/host_programs.h"
#include "tests/support/scratch_files.h"

namespace t2mx::exporter {
namespace {

using motion::SmplxFrame;
using motion::SmplxSequence;

constexpr float kPelvis[3] = {0.003f, -0.35f, 0.012f};

// Every parameter differs by frame and index (value = 0.001 * index + 0.01 * frame + base).
SmplxSequence patterned_sequence(int frames) {
  SmplxSequence s;
  s.fps = 30.0f;
  s.num_expression = 50;
  for (int b = 0; b < 16; ++b) s.betas.push_back(0.1f * static_cast<float>(b) - 0.5f);
  for (int f = 0; f < frames; ++f) {
    SmplxFrame fr;
    float df = 0.01f * static_cast<float>(f);
    fr.global_orient[0] = 0.3f + df;
    fr.global_orient[1] = -0.7f;
    fr.global_orient[2] = 0.2f;
    fr.translation[0] = 0.5f + df;
    fr.translation[1] = 0.9f;
    fr.translation[2] = -0.25f;
    for (int j = 0; j < 21; ++j) {
      for (int k = 0; k < 3; ++k) fr.body_pose[j][k] = 0.001f * static_cast<float>(3 * j + k) + df;
    }
    for (int k = 0; k < 3; ++k) {
      fr.jaw_pose[k] = 0.2f + 0.01f * static_cast<float>(k) + df;
      fr.left_eye_pose[k] = -0.1f + 0.01f * static_cast<float>(k);
      fr.right_eye_pose[k] = 0.1f - 0.01f * static_cast<float>(k);
    }
    for (int j = 0; j < 15; ++j) {
      for (int k = 0; k < 3; ++k) {
        fr.left_hand_pose[j][k] = 0.002f * static_cast<float>(3 * j + k) + df;
        fr.right_hand_pose[j][k] = -0.002f * static_cast<float>(3 * j + k) + df;
      }
    }
    for (int e = 0; e < 50; ++e) fr.expression[e] = 0.02f * static_cast<float>(e) - 0.5f + df;
    s.frames.push_back(fr);
  }
  return s;
}

void expect_frames_near(const SmplxSequence& a, const SmplxSequence& b, float tolerance,
                        bool eyes) {
  ASSERT_EQ(a.frames.size(), b.frames.size());
  for (std::size_t f = 0; f < a.frames.size(); ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    float pa[55][3], pb[55][3];
    motion::frame_to_full_pose(a.frames[f], pa);
    motion::frame_to_full_pose(b.frames[f], pb);
    for (int j = 0; j < 55; ++j) {
      if (!eyes && (j == motion::kLeftEyeJoint || j == motion::kRightEyeJoint)) continue;
      float ra[9], rb[9];
      motion::axis_angle_to_matrix(pa[j], ra);
      motion::axis_angle_to_matrix(pb[j], rb);
      EXPECT_LT(motion::rotation_angle_between(ra, rb), tolerance) << "joint " << j;
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(a.frames[f].translation[k], b.frames[f].translation[k], tolerance);
    for (int e = 0; e < 50; ++e)
      EXPECT_NEAR(a.frames[f].expression[e], b.frames[f].expression[e], tolerance);
  }
}

TEST(SmplxMotionFiles, EveryLayoutRoundTripsThroughItsFile) {
  SmplxSequence s = patterned_sequence(3);
  {
    std::string path = test_support::scratch_path("ours.npz");
    ASSERT_TRUE(write_smplx_motion_file(path.c_str(), s, SmplxFileLayout::kT2mx, kPelvis).is_ok());
    SmplxFileLayout layout;
    auto back = read_smplx_motion_file(path.c_str(), kPelvis, &layout);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(layout, SmplxFileLayout::kT2mx);
    EXPECT_EQ(back->fps, 30.0f);
    EXPECT_EQ(back->betas, s.betas);
    EXPECT_EQ(back->num_expression, 50);
    expect_frames_near(*back, s, 1e-7f, true);
  }
  {
    std::string path = test_support::scratch_path("amass.npz");
    ASSERT_TRUE(write_smplx_motion_file(path.c_str(), s, SmplxFileLayout::kAmass, kPelvis, "female")
                    .is_ok());
    SmplxFileLayout layout;
    auto back = read_smplx_motion_file(path.c_str(), kPelvis, &layout);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(layout, SmplxFileLayout::kAmass);
    EXPECT_EQ(back->fps, 30.0f);
    EXPECT_EQ(back->betas, s.betas);
    expect_frames_near(*back, s, 2e-6f, true);  // Z up and back
  }
  {
    std::string path = test_support::scratch_path("motionx.npy");
    ASSERT_TRUE(
        write_smplx_motion_file(path.c_str(), s, SmplxFileLayout::kMotionX, kPelvis).is_ok());
    SmplxFileLayout layout;
    auto back = read_smplx_motion_file(path.c_str(), kPelvis, &layout);
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(layout, SmplxFileLayout::kMotionX);
    EXPECT_EQ(back->fps, 30.0f);
    EXPECT_EQ(back->betas, std::vector<float>(s.betas.begin(), s.betas.begin() + 10));
    expect_frames_near(*back, s, 1e-7f, /*eyes=*/false);  // Motion-X stores no eyes
    EXPECT_EQ(back->frames[1].left_eye_pose[0], 0.0f);
  }
}

TEST(SmplxMotionFiles, AmassExportIsZUpAboutTheRestPelvis) {
  SmplxSequence s = patterned_sequence(1);
  auto a = make_amass_npz(s, "neutral", kPelvis);
  ASSERT_TRUE(a.ok());
  auto trans = a->find("trans")->to_float64().value();
  // Posed pelvis in Y up: J0 + t; in Z up (x, -z, y); minus J0 again.
  const float* t = s.frames[0].translation;
  EXPECT_NEAR(trans[0], t[0], 1e-6);
  EXPECT_NEAR(trans[1], -(kPelvis[2] + t[2]) - kPelvis[1], 1e-6);
  EXPECT_NEAR(trans[2], (kPelvis[1] + t[1]) - kPelvis[2], 1e-6);
  EXPECT_EQ(a->find("poses")->shape, (std::vector<std::int64_t>{1, 165}));
}

TEST(SmplxMotionFiles, NumpyLoadsAmassAndMotionXWithTheRightKeysShapesAndValues) {
  if (!testing::debian_numpy_available()) GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  SmplxSequence s = patterned_sequence(4);
  std::string ours = test_support::scratch_path("ours.npz");
  std::string amass = test_support::scratch_path("amass.npz");
  std::string motionx = test_support::scratch_path("motionx.npy");
  ASSERT_TRUE(write_smplx_motion_file(ours.c_str(), s, SmplxFileLayout::kT2mx, kPelvis).is_ok());
  ASSERT_TRUE(
      write_smplx_motion_file(amass.c_str(), s, SmplxFileLayout::kAmass, kPelvis, "male").is_ok());
  ASSERT_TRUE(
      write_smplx_motion_file(motionx.c_str(), s, SmplxFileLayout::kMotionX, kPelvis).is_ok());
  std::string script = R"(
import numpy as np
F = 4
o = np.load(')" + ours +
                       R"(')
a = np.load(')" + amass +
                       R"(')
m = np.load(')" + motionx +
                       R"(')
pelvis = np.array([0.003, -0.35, 0.012])
f = np.arange(F)[:, None] * 0.01

# t2mx's own file: the smplx package's argument names.
assert str(o['format']) == 't2mx-smplx-motion-1'
for key, width in [('global_orient', 3), ('transl', 3), ('body_pose', 63), ('jaw_pose', 3),
                   ('leye_pose', 3), ('reye_pose', 3), ('left_hand_pose', 45),
                   ('right_hand_pose', 45), ('expression', 50)]:
    assert o[key].shape == (F, width) and o[key].dtype == np.float32, key
body = 0.001 * np.arange(63)[None, :] + f
assert np.allclose(o['body_pose'], body, atol=1e-6)

# AMASS layout.
for key in ['poses', 'trans', 'betas', 'mocap_frame_rate', 'gender', 'surface_model_type',
            'root_orient', 'pose_body', 'pose_hand', 'pose_jaw', 'pose_eye', 'expression']:
    assert key in a.files, key
assert a['poses'].shape == (F, 165) and a['trans'].shape == (F, 3) and a['betas'].shape == (16,)
assert float(a['mocap_frame_rate']) == 30.0 and str(a['gender']) == 'male'
assert str(a['surface_model_type']) == 'smplx'
assert np.allclose(a['betas'], 0.1 * np.arange(16) - 0.5, atol=1e-6)
p = a['poses']
assert np.allclose(p[:, 3:66], body, atol=1e-6)
assert np.allclose(p[:, 66:69], o['jaw_pose'], atol=1e-7)
assert np.allclose(p[:, 69:72], o['leye_pose'], atol=1e-7) and np.allclose(p[:, 72:75], o['reye_pose'], atol=1e-7)
assert np.allclose(p[:, 75:120], o['left_hand_pose'], atol=1e-7)
assert np.allclose(p[:, 120:165], o['right_hand_pose'], atol=1e-7)
assert np.allclose(a['pose_body'], p[:, 3:66]) and np.allclose(a['pose_hand'], p[:, 75:165])
assert np.allclose(a['root_orient'], p[:, 0:3])
# Z up: turning the AMASS frame back to Y up, (x, y, z) -> (x, z, -y), gives our motion.
z_to_y = np.array([[1, 0, 0], [0, 0, 1], [0, -1, 0]], float)
def rodrigues(v):
    angle = np.linalg.norm(v)
    if angle < 1e-12:
        return np.eye(3)
    k = v / angle
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * K @ K
for i in range(F):
    back = z_to_y @ rodrigues(p[i, 0:3])
    assert np.allclose(back, rodrigues(o['global_orient'][i].astype(float)), atol=1e-5), i
    posed = z_to_y @ (pelvis + a['trans'][i]) - pelvis
    assert np.allclose(posed, o['transl'][i], atol=1e-5), i

# Motion-X 322.
assert m.shape == (F, 322) and m.dtype == np.float32
assert np.array_equal(m[:, 0:3], o['global_orient']) and np.array_equal(m[:, 3:66], o['body_pose'])
assert np.array_equal(m[:, 66:111], o['left_hand_pose']) and np.array_equal(m[:, 111:156], o['right_hand_pose'])
assert np.array_equal(m[:, 156:159], o['jaw_pose']) and np.array_equal(m[:, 159:209], o['expression'])
assert not m[:, 209:309].any()
assert np.array_equal(m[:, 309:312], o['transl'])
assert np.allclose(m[:, 312:322], 0.1 * np.arange(10) - 0.5, atol=1e-6)
print('ok')
)";
  auto run = testing::run_debian_python(script);
  EXPECT_EQ(run.exit_code, 0) << run.output;
}

TEST(SmplxMotionFiles, NumpyMadeAmassAndMotionXFilesAreReadAndTurnedYUp) {
  if (!testing::debian_numpy_available()) GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  std::string base = test_support::scratch_path("np");
  std::string script = R"(
import numpy as np
base = ')" + base + R"('
F = 3
poses = np.zeros((F, 165))
poses[:, 3:66] = 0.001 * np.arange(63)
poses[:, 0] = np.pi / 2          # root turned 90 degrees about Z-up's X
trans = np.tile([1.0, 2.0, 3.0], (F, 1))
np.savez(base + '_old.npz', poses=poses, trans=trans, betas=np.arange(16) * 0.1,
         mocap_framerate=np.array(120.0), gender=np.array('female'), dmpls=np.zeros((F, 8)))
np.savez_compressed(base + '_new.npz', poses=poses.astype(np.float32), trans=trans,
                    betas=np.arange(10) * 0.1, mocap_frame_rate=np.array(60.0),
                    gender=np.array('male'))
np.savez(base + '_norate.npz', poses=poses, trans=trans)
np.savez(base + '_badposes.npz', poses=np.zeros((F, 100)), trans=trans, mocap_frame_rate=30.0)
m = np.zeros((F, 322), np.float32)
m[:, 3:66] = 0.001 * np.arange(63)
m[:, 309:312] = [0.5, 0.9, -0.2]
m[:, 312:322] = np.arange(10) * 0.01
m[:, 159:209] = 0.3
np.save(base + '_motionx.npy', m)
np.save(base + '_motionx_bad.npy', np.zeros((F, 321), np.float32))
)";
  auto run = testing::run_debian_python(script);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const float zero[3] = {0, 0, 0};

  for (const char* file : {"_old.npz", "_new.npz"}) {
    SCOPED_TRACE(file);
    auto s = read_smplx_motion_file((base + file).c_str(), zero);
    ASSERT_TRUE(s.ok()) << s.status().message();
    EXPECT_EQ(s->fps, std::string(file) == "_old.npz" ? 120.0f : 60.0f);
    EXPECT_EQ(s->betas.size(), std::string(file) == "_old.npz" ? 16u : 10u);
    ASSERT_EQ(s->frames.size(), 3u);
    // Z-up (1, 2, 3) is Y-up (1, 3, -2) (pelvis at the origin here).
    EXPECT_NEAR(s->frames[2].translation[0], 1.0f, 1e-6f);
    EXPECT_NEAR(s->frames[2].translation[1], 3.0f, 1e-6f);
    EXPECT_NEAR(s->frames[2].translation[2], -2.0f, 1e-6f);
    // A 90 degree turn about X in Z up followed by the -90 degree turn to Y up: identity.
    float r[9];
    motion::axis_angle_to_matrix(s->frames[0].global_orient, r);
    const float identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    EXPECT_LT(motion::rotation_angle_between(r, identity), 1e-5f);
    EXPECT_NEAR(s->frames[1].body_pose[20][2], 0.062f, 1e-6f);
  }
  auto norate = read_smplx_motion_file((base + "_norate.npz").c_str(), zero);
  ASSERT_FALSE(norate.ok());
  EXPECT_NE(std::string(norate.status().message()).find("'mocap_frame_rate' nor 'mocap_framerate'"),
            std::string::npos)
      << norate.status().message();
  auto badposes = read_smplx_motion_file((base + "_badposes.npz").c_str(), zero);
  ASSERT_FALSE(badposes.ok());
  EXPECT_NE(std::string(badposes.status().message()).find("key 'poses' has shape (3, 100)"),
            std::string::npos)
      << badposes.status().message();

  auto mx = read_smplx_motion_file((base + "_motionx.npy").c_str(), zero);
  ASSERT_TRUE(mx.ok()) << mx.status().message();
  EXPECT_EQ(mx->fps, 30.0f);
  EXPECT_NEAR(mx->frames[2].body_pose[20][2], 0.062f, 1e-6f);
  EXPECT_NEAR(mx->frames[0].translation[1], 0.9f, 1e-6f);
  EXPECT_NEAR(mx->frames[0].expression[49], 0.3f, 1e-6f);
  EXPECT_NEAR(mx->betas[9], 0.09f, 1e-6f);
  auto mx_bad = read_smplx_motion_file((base + "_motionx_bad.npy").c_str(), zero);
  ASSERT_FALSE(mx_bad.ok());
  EXPECT_NE(std::string(mx_bad.status().message()).find("shape (3, 321), expected (frames, 322)"),
            std::string::npos)
      << mx_bad.status().message();
}

}  // namespace
}  // namespace t2mx::exporter
