// Rig + SMPL-X sequence -> exporters, and `t2mx export` run in-process: the shaped skeleton
// and mesh follow the rig; every output format is written and reads back (the glb passes the
// validator); good inputs of each layout exit 0, bad ones exit 1 with the reason on stderr,
// usage errors exit 2.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "runtime/export/bvh.h"
#include "runtime/export/motion_export.h"
#include "runtime/export/npy.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/motion/rotation.h"
#include "runtime/rig/rig.h"
#include "tests/export/fixtures.h"
#include "tests/export/gltf_validator.h"
#include "tests/export/host_programs.h"
#include "tests/export/in_process_command.h"
#include "tests/export/test_rig.h"
#include "tests/support/fifo_input.h"
#include "tests/support/scratch_files.h"
#include "tools/t2mx/export_command.h"

namespace t2mx::exporter {
namespace {

using motion::SmplxSequence;

struct RigFixture {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  std::string path = test_support::scratch_path("rig.t2mxrig");
};

SmplxSequence small_sequence(int frames) {
  SmplxSequence s;
  s.num_expression = 3;
  s.betas = {1.0f, 2.0f};
  for (int f = 0; f < frames; ++f) {
    motion::SmplxFrame fr;
    fr.global_orient[1] = 0.1f * static_cast<float>(f);
    fr.translation[0] = 0.05f * static_cast<float>(f);
    fr.body_pose[3][0] = 0.4f;  // left knee
    fr.jaw_pose[0] = 0.2f;
    fr.left_hand_pose[2][2] = 0.3f;
    fr.expression[0] = 0.5f;
    fr.expression[2] = -0.25f * static_cast<float>(f);
    s.frames.push_back(fr);
  }
  return s;
}

using tools::testing::CommandRun;
using tools::testing::read_and_close;

CommandRun run_export_command(std::vector<std::string> args) {
  return tools::testing::run_in_process(&tools::export_command, "export", std::move(args));
}

TEST(MotionExport, SkeletonAndMeshFollowTheRigShapeSkinAndExpression) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  auto rig = rig::Rig::open(fx.path.c_str());
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  SmplxSequence s = small_sequence(2);

  ExportSkeleton skeleton = skeleton_from_rig(*rig, s.betas);
  ASSERT_EQ(skeleton.num_joints(), 55);
  EXPECT_EQ(skeleton.names[18], "left_elbow");
  for (std::size_t j : {0u, 7u, 40u}) {
    const auto& p = fx.skeleton.rest_positions[j];
    // betas (1, 2): +5 cm up, x stretched by 2 %.
    EXPECT_NEAR(skeleton.rest_positions[j][0], p[0] * 1.02f, 1e-6f);
    EXPECT_NEAR(skeleton.rest_positions[j][1], p[1] + 0.05f, 1e-6f);
    EXPECT_NEAR(skeleton.rest_positions[j][2], p[2], 1e-6f);
  }
  float pelvis[3];
  pelvis_rest_from_rig(*rig, s.betas, pelvis);
  EXPECT_NEAR(pelvis[1], fx.skeleton.rest_positions[0][1] + 0.05f, 1e-6f);

  auto mesh = mesh_from_rig(*rig, s);
  ASSERT_TRUE(mesh.ok()) << mesh.status().message();
  EXPECT_EQ(mesh->num_vertices(), 110u);
  EXPECT_EQ(mesh->indices.size(), 54u * 3);
  EXPECT_NEAR(mesh->positions[3 * 10 + 1], skeleton.rest_positions[5][1], 1e-6f);
  // Vertex 1 had five influences: the four largest, renormalised (0.4 .. 0.12 over 0.92).
  EXPECT_EQ(std::vector<std::uint16_t>(mesh->joints.begin() + 4, mesh->joints.begin() + 8),
            (std::vector<std::uint16_t>{0, 1, 2, 3}));
  EXPECT_NEAR(mesh->weights[4], 0.4f / 0.92f, 1e-6f);
  EXPECT_NEAR(mesh->weights[7], 0.12f / 0.92f, 1e-6f);
  ASSERT_EQ(mesh->morph_targets.size(), 3u);
  EXPECT_EQ(mesh->morph_targets[0].name, "smile");
  EXPECT_EQ(mesh->morph_targets[2].name, "open");
  EXPECT_FLOAT_EQ(mesh->morph_targets[1].deltas[45 * 3 + 1], -0.006f);  // support vertex 3 = 45
  EXPECT_FLOAT_EQ(mesh->morph_targets[1].deltas[0], 0.0f);              // outside the support
  ASSERT_EQ(mesh->morph_weights.size(), 6u);
  EXPECT_FLOAT_EQ(mesh->morph_weights[3 + 2], -0.25f);

  auto animation = animation_from_sequence(s);
  ASSERT_TRUE(animation.ok());
  EXPECT_FLOAT_EQ(animation->root_translations[3], 0.05f);
  float expected[9];
  const float knee[3] = {0.4f, 0.0f, 0.0f};
  motion::axis_angle_to_matrix(knee, expected);
  for (int e = 0; e < 9; ++e)
    EXPECT_FLOAT_EQ(animation->local_rotations[(55 + 4) * 9 + static_cast<std::size_t>(e)],
                    expected[e]);
}

TEST(MotionExport, EveryFormatIsWrittenAndReadsBack) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  auto rig = rig::Rig::open(fx.path.c_str());
  ASSERT_TRUE(rig.ok());
  SmplxSequence s = small_sequence(3);

  std::string bvh = test_support::scratch_path("m.bvh");
  ASSERT_TRUE(export_motion(s, &*rig, ExportFormat::kBvh, bvh).is_ok());
  auto b = read_bvh_file(bvh.c_str());
  ASSERT_TRUE(b.ok()) << b.status().message();
  EXPECT_EQ(b->joints.size(), 55u);
  EXPECT_EQ(b->num_frames, 3);
  float pelvis[3];
  pelvis_rest_from_rig(*rig, s.betas, pelvis);
  float t[3];
  bvh_local_translation(*b, 2, 0, t);
  EXPECT_NEAR(t[0], pelvis[0] + 0.1f, 1e-5f);

  // Our BVH reads back as the same SMPL-X motion (rotations, translation, fps).
  SmplxFileLayout bvh_layout;
  auto from_bvh = read_smplx_motion_file(bvh.c_str(), pelvis, &bvh_layout);
  ASSERT_TRUE(from_bvh.ok()) << from_bvh.status().message();
  EXPECT_EQ(bvh_layout, SmplxFileLayout::kBvh);
  EXPECT_NEAR(from_bvh->fps, 30.0f, 1e-4f);
  ASSERT_EQ(from_bvh->frames.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f) {
    float a[55][3], b[55][3];
    motion::frame_to_full_pose(s.frames[f], a);
    motion::frame_to_full_pose(from_bvh->frames[f], b);
    for (int j = 0; j < 55; ++j) {
      float ra[9], rb[9];
      motion::axis_angle_to_matrix(a[j], ra);
      motion::axis_angle_to_matrix(b[j], rb);
      EXPECT_LT(motion::rotation_angle_between(ra, rb), 1e-4f) << "frame " << f << " joint " << j;
    }
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(from_bvh->frames[f].translation[k], s.frames[f].translation[k], 1e-5f);
  }

  for (ExportFormat format : {ExportFormat::kAmass, ExportFormat::kT2mx, ExportFormat::kMotionX}) {
    std::string path =
        test_support::scratch_path(format == ExportFormat::kMotionX ? "m.npy" : "m.npz");
    ASSERT_TRUE(export_motion(s, &*rig, format, path).is_ok());
    auto back = read_smplx_motion_file(path.c_str(), pelvis);
    ASSERT_TRUE(back.ok()) << back.status().message();
    ASSERT_EQ(back->frames.size(), 3u);
    EXPECT_NEAR(back->frames[2].translation[0], 0.1f, 1e-5f);
    EXPECT_NEAR(back->frames[1].body_pose[3][0], 0.4f, 1e-5f);
    EXPECT_NEAR(back->frames[2].expression[2], -0.5f, 1e-6f);
  }

  std::string why;
  if (!testing::validator_available(&why)) GTEST_SKIP() << why;
  std::string glb = test_support::scratch_path("m.glb");
  ASSERT_TRUE(export_motion(s, &*rig, ExportFormat::kGlb, glb).is_ok());
  testing::ValidatorReport report = testing::validate_glb(glb);
  ASSERT_EQ(report.exit_code, 0) << report.raw;
  EXPECT_EQ(report.number("numErrors"), 0) << report.raw;
  auto mesh = report.all("mesh");
  ASSERT_EQ(mesh.size(), 1u);
  EXPECT_EQ(mesh[0],
            (std::vector<std::string>{"mesh", "110", "162", "3", "smile", "frown", "open"}));
  EXPECT_EQ(report.all("weights").size(), 3u);
}

TEST(ExportCommand, ConvertsEachInputLayoutToEachFormat) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  SmplxSequence s = small_sequence(2);
  auto rig = rig::Rig::open(fx.path.c_str());
  ASSERT_TRUE(rig.ok());
  float pelvis[3];
  pelvis_rest_from_rig(*rig, s.betas, pelvis);
  const float zero[3] = {0, 0, 0};
  std::string ours = test_support::scratch_path("in_ours.npz");
  std::string amass = test_support::scratch_path("in_amass.npz");
  std::string motionx = test_support::scratch_path("in_motionx.npy");
  ASSERT_TRUE(write_smplx_motion_file(ours.c_str(), s, SmplxFileLayout::kT2mx, zero).is_ok());
  ASSERT_TRUE(write_smplx_motion_file(amass.c_str(), s, SmplxFileLayout::kAmass, pelvis).is_ok());
  ASSERT_TRUE(write_smplx_motion_file(motionx.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  std::string bvh = test_support::scratch_path("in.bvh");
  ASSERT_TRUE(export_motion(s, &*rig, ExportFormat::kBvh, bvh).is_ok());
  for (const std::string& input : {ours, amass, motionx, bvh}) {
    for (const char* ext : {".bvh", ".glb", ".npz", ".npy"}) {
      SCOPED_TRACE(input + " -> " + ext);
      std::string output = test_support::scratch_path(std::string("out") + ext);
      std::remove(output.c_str());
      CommandRun run = run_export_command({input, "-o", output, "--rig", fx.path});
      EXPECT_EQ(run.exit_code, 0) << run.err;
      EXPECT_NE(run.out.find("2 frames at 30 fps"), std::string::npos) << run.out;
      std::FILE* f = std::fopen(output.c_str(), "rb");
      ASSERT_NE(f, nullptr);
      std::fclose(f);
    }
  }
  // The AMASS output of an AMASS input keeps the motion (Z up -> Y up -> Z up about the pelvis).
  std::string out = test_support::scratch_path("roundtrip.npz");
  ASSERT_EQ(
      run_export_command({amass, "-o", out, "--rig", fx.path, "--gender", "female"}).exit_code, 0);
  auto back = read_smplx_motion_file(out.c_str(), pelvis);
  ASSERT_TRUE(back.ok()) << back.status().message();
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(back->frames[1].translation[k], s.frames[1].translation[k], 1e-5f);
  EXPECT_NEAR(back->frames[1].global_orient[1], 0.1f, 1e-5f);
  auto archive = read_npz_file(out.c_str());
  ASSERT_TRUE(archive.ok());
  EXPECT_EQ(archive->find("gender")->string_at(0).value(), "female");
}

TEST(ExportCommand, A60FpsAmassFileIsResampledTo30FpsForBvhUnlessFpsSaysOtherwise) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  auto rig = rig::Rig::open(fx.path.c_str());
  ASSERT_TRUE(rig.ok());
  SmplxSequence s = small_sequence(7);  // 0.1 s at 60 fps
  s.fps = 60.0f;
  float pelvis[3];
  pelvis_rest_from_rig(*rig, s.betas, pelvis);
  std::string amass = test_support::scratch_path("in_amass60.npz");
  ASSERT_TRUE(write_smplx_motion_file(amass.c_str(), s, SmplxFileLayout::kAmass, pelvis).is_ok());

  std::string bvh = test_support::scratch_path("amass60.bvh");
  CommandRun run = run_export_command({amass, "-o", bvh, "--rig", fx.path});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("7 frames at 60 fps (AMASS)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("resampled: 4 frames at 30 fps"), std::string::npos) << run.out;
  std::FILE* f = std::fopen(bvh.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::string text = read_and_close(f);  // closes f
  EXPECT_NE(text.find("Frames: 4\nFrame Time: 0.033333"), std::string::npos);
  // 30 fps frame k lies on 60 fps frame 2k, so its values are the source's.
  auto back = read_smplx_motion_file(bvh.c_str(), pelvis);
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->frames.size(), 4u);
  EXPECT_NEAR(back->fps, 30.0f, 1e-3f);
  for (int k = 0; k < 4; ++k) {
    SCOPED_TRACE(k);
    const motion::SmplxFrame& want = s.frames[static_cast<std::size_t>(2 * k)];
    const motion::SmplxFrame& got = back->frames[static_cast<std::size_t>(k)];
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got.translation[c], want.translation[c], 1e-4f);
      EXPECT_NEAR(got.global_orient[c], want.global_orient[c], 1e-4f);
    }
    EXPECT_NEAR(got.body_pose[3][0], 0.4f, 1e-4f);
  }

  // --fps 0 keeps the source's 60 fps; --fps 20 takes every third frame.
  ASSERT_EQ(run_export_command({amass, "-o", bvh, "--rig", fx.path, "--fps", "0"}).exit_code, 0);
  auto kept = read_smplx_motion_file(bvh.c_str(), pelvis);
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->frames.size(), 7u);
  EXPECT_NEAR(kept->fps, 60.0f, 1e-2f);
  ASSERT_EQ(run_export_command({amass, "-o", bvh, "--rig", fx.path, "--fps", "20"}).exit_code, 0);
  auto third = read_smplx_motion_file(bvh.c_str(), pelvis);
  ASSERT_TRUE(third.ok());
  ASSERT_EQ(third->frames.size(), 3u);
  EXPECT_NEAR(third->frames[2].translation[0], s.frames[6].translation[0], 1e-4f);
  EXPECT_EQ(run_export_command({amass, "-o", bvh, "--rig", fx.path, "--fps", "-1"}).exit_code, 2);
  EXPECT_EQ(run_export_command({amass, "-o", bvh, "--rig", fx.path, "--fps", "x"}).exit_code, 2);
  // The npz output keeps the source's rate by default.
  std::string npz = test_support::scratch_path("amass60_out.npz");
  ASSERT_EQ(run_export_command({amass, "-o", npz, "--rig", fx.path}).exit_code, 0);
  auto same = read_smplx_motion_file(npz.c_str(), pelvis);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->frames.size(), 7u);
  EXPECT_EQ(same->fps, 60.0f);
}

TEST(ExportCommand, RigSearchIsEnvThenBesideTheExecutableThenTheSourceTree) {
  const std::vector<std::string> candidates = tools::standin_rig_candidates();
  ASSERT_EQ(candidates.size(), 2u);
  const std::string beside = "/../share/t2mx/standin.t2mxrig";
  ASSERT_GE(candidates[0].size(), beside.size());
  EXPECT_EQ(candidates[0].substr(candidates[0].size() - beside.size()), beside);
  EXPECT_EQ(candidates[0][0], '/');
  const std::string source = "/assets/standin.t2mxrig";
  EXPECT_EQ(candidates[1].substr(candidates[1].size() - source.size()), source);
  // $T2MX_RIG wins, and a missing one is reported by its path.
  const std::string missing = test_support::scratch_path("no_such.t2mxrig");
  ::setenv("T2MX_RIG", missing.c_str(), 1);
  EXPECT_EQ(tools::default_rig_path(), missing);
  SmplxSequence s = small_sequence(2);
  std::string motion = test_support::scratch_path("env_rig_in.npy");
  const float zero[3] = {0, 0, 0};
  ASSERT_TRUE(write_smplx_motion_file(motion.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  CommandRun run = run_export_command({motion, "-o", test_support::scratch_path("env_rig.bvh")});
  ::unsetenv("T2MX_RIG");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
}

// Found by adversarial testing: each of these aborted `t2mx export` (frame counts past int, or
// billions of frames asked for); now each is refused naming the file and the field.
TEST(ExportCommand, FrameRatesOutsideTheLimitsAreRefusedNamingTheField) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  const SmplxSequence s = small_sequence(3);
  const float zero[3] = {0, 0, 0};
  const std::string motionx = test_support::scratch_path("m.npy");
  ASSERT_TRUE(write_smplx_motion_file(motionx.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  const std::string bvh = test_support::scratch_path("o.bvh");
  EXPECT_EQ(run_export_command({motionx, "-o", bvh, "--rig", fx.path, "--fps", "1e9"}).exit_code,
            2);

  Result<NpzArchive> amass = make_amass_npz(s, "neutral", zero);
  ASSERT_TRUE(amass.ok());
  amass->set("mocap_frame_rate", make_float64_scalar(1e-6));
  const std::string amass_path = test_support::scratch_path("slow_amass.npz");
  ASSERT_TRUE(write_npz_file(amass_path.c_str(), *amass, NpzCompression::kDeflate).is_ok());
  CommandRun run = run_export_command({amass_path, "-o", bvh, "--rig", fx.path});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find(amass_path + ": key 'mocap_frame_rate' is 1e-06, expected a frame rate "
                                      "in [1, 1000]"),
            std::string::npos)
      << run.err;

  Result<NpzArchive> ours = make_t2mx_motion_npz(s);
  ASSERT_TRUE(ours.ok());
  ours->set("fps", make_float32_array({}, {1e-45f}));
  const std::string ours_path = test_support::scratch_path("denormal_fps.npz");
  ASSERT_TRUE(write_npz_file(ours_path.c_str(), *ours, NpzCompression::kDeflate).is_ok());
  run = run_export_command({ours_path, "-o", bvh, "--rig", fx.path});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("key 'fps' is 1.4013e-45, expected a frame rate in [1, 1000]"),
            std::string::npos)
      << run.err;

  ASSERT_EQ(run_export_command({motionx, "-o", bvh, "--rig", fx.path}).exit_code, 0);
  std::FILE* f = std::fopen(bvh.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::string text = read_and_close(f);
  const std::size_t at = text.find("Frame Time: ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "Frame Time: 1000000");
  const std::string slow_bvh = test_support::scratch_path("slow.bvh");
  f = std::fopen(slow_bvh.c_str(), "wb");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  run = run_export_command({slow_bvh, "-o", test_support::scratch_path("o.glb"), "--rig", fx.path});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("Frame Time 1e+06 s is 1e-06 fps"), std::string::npos) << run.err;
}

// Found by adversarial testing: a mistyped $T2MX_RIG fell back to the stand-in rig without a
// word for .npz/.npy output (whose AMASS translation then moved by the rigs' pelvis difference).
TEST(ExportCommand, AMistypedRigInTheEnvironmentIsAnErrorForEveryFormat) {
  const SmplxSequence s = small_sequence(2);
  const float zero[3] = {0, 0, 0};
  const std::string motion = test_support::scratch_path("in.npy");
  ASSERT_TRUE(write_smplx_motion_file(motion.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  const std::string missing = test_support::scratch_path("standin.t2mxirg");
  ::setenv("T2MX_RIG", missing.c_str(), 1);
  const CommandRun npz = run_export_command({motion, "-o", test_support::scratch_path("o.npz")});
  const CommandRun npy = run_export_command({motion, "-o", test_support::scratch_path("o.npy")});
  ::unsetenv("T2MX_RIG");
  for (const CommandRun* run : {&npz, &npy}) {
    EXPECT_EQ(run->exit_code, 1);
    EXPECT_NE(run->err.find("rig from $T2MX_RIG: cannot open '" + missing + "'"), std::string::npos)
        << run->err;
  }
}

TEST(ExportCommand, AFifoAsTheMotionIsRefusedWithoutBlocking) {
  const std::string out = test_support::scratch_path("fifo_out.npz");
  Status status = test_support::read_from_fifo("motion.npz", [&](const std::string& path) {
    const CommandRun run = run_export_command({path, "-o", out});
    return run.exit_code == 1 && run.err.find("is not a regular file (a FIFO)") != std::string::npos
               ? Status::success()
               : Status::error(StatusCode::kInternal, "exit %d: %s", run.exit_code,
                               run.err.c_str());
  });
  EXPECT_TRUE(status.is_ok()) << status.message();
}

// Keeps the process's file-size limit at `bytes` (writes past it fail with EFBIG instead of a
// signal) for its lifetime: how a full disk looks to a writer.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit limited = saved_;
    limited.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &limited);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_handler_);
  }

 private:
  rlimit saved_{};
  void (*previous_handler_)(int) = nullptr;
};

// Found by adversarial testing: every export format was written in place, so a failed write
// (a full disk) truncated an existing file. Now the old file stays, no temporary is left, and
// the message names the path given.
TEST(ExportCommand, AFailedWriteLeavesTheExistingOutputAsItWas) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  const SmplxSequence s = small_sequence(30);
  const float zero[3] = {0, 0, 0};
  const std::string motion = test_support::scratch_path("long.npy");
  ASSERT_TRUE(write_smplx_motion_file(motion.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  const std::string folder = test_support::scratch_folder("out");
  for (const char* name : {"old.glb", "old.bvh", "old.npz", "old.npy"}) {
    SCOPED_TRACE(name);
    const std::string out = folder + "/" + name;
    std::FILE* f = std::fopen(out.c_str(), "wb");
    std::fputs("the previous export", f);
    std::fclose(f);
    CommandRun run;
    {
      const FileSizeLimit limit(1024);
      run = run_export_command({motion, "-o", out, "--rig", fx.path});
    }
    EXPECT_EQ(run.exit_code, 1) << run.out;
    EXPECT_NE(run.err.find("cannot write '" + out + "'"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find(".tmp-"), std::string::npos) << run.err;
    f = std::fopen(out.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(read_and_close(f), "the previous export");
  }
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().string().find(".tmp-"), std::string::npos) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 4u);
}

TEST(ExportCommand, TheStandInRigIsTheDefaultAndGivesAValidGlb) {
  ::unsetenv("T2MX_RIG");
  const std::string rig_path = tools::default_rig_path();
  std::FILE* f = std::fopen(rig_path.c_str(), "rb");
  if (f == nullptr) GTEST_SKIP() << "no stand-in rig at " << rig_path;
  std::fclose(f);
  std::string why;
  if (!testing::validator_available(&why)) GTEST_SKIP() << why;
  SmplxSequence s = small_sequence(3);
  std::string motion = test_support::scratch_path("standin_in.npy");
  const float zero[3] = {0, 0, 0};
  ASSERT_TRUE(write_smplx_motion_file(motion.c_str(), s, SmplxFileLayout::kMotionX, zero).is_ok());
  std::string glb = test_support::scratch_path("standin.glb");
  CommandRun run = run_export_command({motion, "-o", glb});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  testing::ValidatorReport report = testing::validate_glb(glb);
  ASSERT_EQ(report.exit_code, 0) << report.raw;
  EXPECT_EQ(report.number("numErrors"), 0) << report.raw;
  EXPECT_EQ(report.all("joint").size(), 55u);
  ASSERT_EQ(report.all("mesh").size(), 1u);
  EXPECT_GE(report.all("mesh")[0].size(), 4u);
  // Motion-X carries 50 expression values; the morph weights follow the first ones.
  auto weights = report.all("weights");
  if (std::atoi(report.all("mesh")[0][3].c_str()) > 0) {
    ASSERT_EQ(weights.size(), 3u);
    EXPECT_FLOAT_EQ(std::strtof(weights[0][2].c_str(), nullptr), 0.5f);
  }
}

TEST(ExportCommand, BadInputsExitOneAndUsageErrorsExitTwo) {
  RigFixture fx;
  ASSERT_TRUE(testing::write_test_rig(fx.skeleton, fx.path).is_ok());
  std::string garbage = test_support::scratch_path("garbage.npz");
  ASSERT_TRUE(write_binary_file(garbage.c_str(), std::vector<std::uint8_t>(100, 'x')).is_ok());
  std::string out = test_support::scratch_path("out.glb");

  CommandRun bad = run_export_command({garbage, "-o", out, "--rig", fx.path});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("end-of-central-directory"), std::string::npos) << bad.err;

  CommandRun missing =
      run_export_command({test_support::scratch_path("nothing.npz"), "-o", out, "--rig", fx.path});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("cannot open"), std::string::npos) << missing.err;

  std::string wrong_shape = test_support::scratch_path("wrong.npy");
  ASSERT_TRUE(
      write_npy_file(wrong_shape.c_str(), make_float32_array({2, 7}, std::vector<float>(14, 0.0f)))
          .is_ok());
  CommandRun shape = run_export_command({wrong_shape, "-o", out, "--rig", fx.path});
  EXPECT_EQ(shape.exit_code, 1);
  EXPECT_NE(shape.err.find("expected (frames, 322)"), std::string::npos) << shape.err;

  CommandRun bad_rig = run_export_command({garbage, "-o", out, "--rig", garbage});
  EXPECT_EQ(bad_rig.exit_code, 1);
  EXPECT_NE(bad_rig.err.find("rig:"), std::string::npos) << bad_rig.err;

  EXPECT_EQ(run_export_command({garbage, "-o", test_support::scratch_path("out.fbx")}).exit_code,
            2);
  EXPECT_EQ(run_export_command({garbage}).exit_code, 2);
  EXPECT_EQ(run_export_command({}).exit_code, 2);
  EXPECT_EQ(run_export_command({garbage, "-o"}).exit_code, 2);
  EXPECT_EQ(run_export_command({garbage, "-o", out, "--frobnicate"}).exit_code, 2);
  CommandRun help = run_export_command({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("usage: t2mx export MOTION"), std::string::npos);
  EXPECT_NE(help.out.find("--fps F"), std::string::npos);
  EXPECT_NE(help.out.find("share/t2mx/standin.t2mxrig"), std::string::npos);
}

}  // namespace
}  // namespace t2mx::exporter
