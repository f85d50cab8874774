// RigDriver against the double-precision SMPL-X reference: random poses, betas and expressions
// (joints and vertices within 1e-5 m), rest pose, fp16 correctives, joints-only mode, argument
// errors, and no heap allocation per frame.
#include "runtime/rig/rig_driver.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "runtime/rig/skinning_kernels.h"
#include "tests/rig/random_rig.h"
#include "tests/support/allocation_counter.h"

namespace t2mx::rig {
namespace {

using testing::DenseRig;
using testing::RandomRigOptions;

constexpr double kToleranceMetres = 1e-5;

// A driver with its own 64-byte aligned workspace.
struct DriverWithWorkspace {
  std::unique_ptr<std::uint8_t[]> storage;
  std::unique_ptr<RigDriver> driver;
  std::vector<float> vertices;
};

DriverWithWorkspace make_driver(const Rig& rig, RigDriverOptions options = {}) {
  DriverWithWorkspace out;
  const std::size_t bytes = RigDriver::workspace_bytes(rig, options);
  out.storage.reset(new std::uint8_t[bytes + 64]);
  auto* base = out.storage.get();
  base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
  Result<RigDriver> driver = RigDriver::create(rig, options, base, bytes);
  EXPECT_TRUE(driver.ok()) << driver.status().message();
  if (driver.ok()) out.driver = std::make_unique<RigDriver>(std::move(driver).value());
  out.vertices.resize(RigDriver::vertex_floats(rig, options));
  return out;
}

double max_difference(const std::vector<double>& expected, const float* actual) {
  double worst = 0.0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    worst = testing::worse_of(worst, std::fabs(expected[i] - static_cast<double>(actual[i])));
  }
  return worst;
}

std::vector<double> widen(const std::vector<float>& values) {
  return std::vector<double>(values.begin(), values.end());
}

// Poses `rig` with the driver and the reference for one random frame; returns the worst joint
// and vertex differences.
void compare_with_reference(const DenseRig& dense, DriverWithWorkspace& subject, unsigned seed,
                            double* joint_error, double* vertex_error) {
  const std::vector<float> betas = testing::random_coefficients(seed, dense.num_shape, 2.0f);
  const std::vector<float> expression =
      testing::random_coefficients(seed + 1, dense.num_expression, 2.0f);
  const std::vector<float> pose = testing::random_full_pose(seed + 2, 1.2f);
  const double translation[3] = {0.3, -0.2, 1.5};

  ASSERT_TRUE(subject.driver->set_shape(betas.data(), betas.size()).is_ok());
  RigFrame frame;
  frame.full_pose = pose.data();
  frame.expression = expression.data();
  frame.num_expression = expression.size();
  for (int c = 0; c < 3; ++c) frame.translation[c] = static_cast<float>(translation[c]);
  RigJoints joints;
  const Status status =
      subject.driver->pose(frame, &joints, subject.vertices.data(), subject.vertices.size());
  ASSERT_TRUE(status.is_ok()) << status.message();

  const testing::ReferenceOutput expected = testing::smplx_reference_forward(
      dense, widen(betas), widen(expression), widen(pose), translation);
  *joint_error = max_difference(expected.joints, &joints.world_positions[0][0]);
  *vertex_error =
      subject.vertices.empty() ? 0.0 : max_difference(expected.vertices, subject.vertices.data());
}

TEST(RigDriver, MatchesDoublePrecisionReferenceForRandomPosesShapesAndExpressions) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  ASSERT_GT(loaded.rig->num_joint_correctives(), 0);
  DriverWithWorkspace subject = make_driver(*loaded.rig);
  for (unsigned seed = 1; seed <= 40; seed += 13) {
    double joint_error = 0.0, vertex_error = 0.0;
    compare_with_reference(random.dense, subject, seed, &joint_error, &vertex_error);
    EXPECT_LT(joint_error, kToleranceMetres) << "seed " << seed;
    EXPECT_LT(vertex_error, kToleranceMetres) << "seed " << seed;
  }
}

TEST(RigDriver, MatchesTheReferenceWithDenseCorrectivesInBothValueTypes) {
  for (const bool fp16 : {false, true}) {
    RandomRigOptions options;
    options.num_vertices = 200;
    options.dense_correctives = true;
    options.correctives_fp16 = fp16;
    testing::RandomRig random = testing::make_random_rig(options);
    if (fp16) testing::round_posedirs_to_half(&random.dense);
    testing::LoadedRig loaded = testing::load_rig(random.source);
    ASSERT_NE(loaded.rig, nullptr);
    ASSERT_EQ(loaded.rig->joint_corrective(0).num_vertices, 200u);
    DriverWithWorkspace subject = make_driver(*loaded.rig);
    double joint_error = 0.0, vertex_error = 0.0;
    compare_with_reference(random.dense, subject, 9, &joint_error, &vertex_error);
    EXPECT_LT(joint_error, kToleranceMetres) << "fp16 " << fp16;
    EXPECT_LT(vertex_error, kToleranceMetres) << "fp16 " << fp16;
  }
}

TEST(RigDriver, Fp16CorrectivesMatchTheirRoundedValuesAndStayCloseToFp32) {
  RandomRigOptions options;
  options.correctives_fp16 = true;
  testing::RandomRig random = testing::make_random_rig(options);
  testing::LoadedRig half_rig = testing::load_rig(random.source);
  ASSERT_NE(half_rig.rig, nullptr);
  ASSERT_TRUE(half_rig.rig->correctives_are_fp16());
  random.source.correctives_fp16 = false;
  testing::LoadedRig full_rig = testing::load_rig(random.source);
  ASSERT_NE(full_rig.rig, nullptr);

  DriverWithWorkspace half = make_driver(*half_rig.rig);
  DriverWithWorkspace full = make_driver(*full_rig.rig);
  DenseRig rounded = random.dense;
  testing::round_posedirs_to_half(&rounded);
  double joint_error = 0.0, vertex_error = 0.0;
  compare_with_reference(rounded, half, 5, &joint_error, &vertex_error);
  EXPECT_LT(vertex_error, kToleranceMetres);
  compare_with_reference(random.dense, full, 5, &joint_error, &vertex_error);
  EXPECT_LT(vertex_error, kToleranceMetres);
  double worst = 0.0;
  for (std::size_t i = 0; i < half.vertices.size(); ++i) {
    worst = testing::worse_of(worst, std::fabs(half.vertices[i] - full.vertices[i]));
  }
  EXPECT_GT(worst, 0.0);   // fp16 storage really is in use
  EXPECT_LT(worst, 5e-4);  // and costs well under a millimetre
}

TEST(RigDriver, RestPoseWithZeroShapeReturnsTheTemplate) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  DriverWithWorkspace subject = make_driver(*loaded.rig);
  const std::vector<float> pose(165, 0.0f);
  RigFrame frame;
  frame.full_pose = pose.data();
  RigJoints joints;
  ASSERT_TRUE(subject.driver->pose(frame, &joints, subject.vertices.data(), subject.vertices.size())
                  .is_ok());
  for (std::size_t i = 0; i < subject.vertices.size(); ++i) {
    ASSERT_NEAR(subject.vertices[i], random.source.template_vertices[i], 1e-6) << i;
  }
  for (int j = 0; j < motion::kNumJoints; ++j) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(joints.world_positions[j][c], loaded.rig->template_joints()[j * 3 + c], 1e-6);
    }
  }
}

TEST(RigDriver, JointsOnlyModeNeedsNoMeshMemoryAndGivesTheSameJoints) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  RigDriverOptions joints_only;
  joints_only.skin_vertices = false;
  EXPECT_LT(RigDriver::workspace_bytes(*loaded.rig, joints_only),
            RigDriver::workspace_bytes(*loaded.rig, RigDriverOptions{}) -
                2 * 3 * sizeof(float) * loaded.rig->num_vertices() + 64);
  EXPECT_EQ(RigDriver::vertex_floats(*loaded.rig, joints_only), 0u);
  DriverWithWorkspace light = make_driver(*loaded.rig, joints_only);
  DriverWithWorkspace full = make_driver(*loaded.rig);
  double light_joints = 0.0, full_joints = 0.0, ignored = 0.0;
  compare_with_reference(random.dense, light, 3, &light_joints, &ignored);
  compare_with_reference(random.dense, full, 3, &full_joints, &ignored);
  EXPECT_LT(light_joints, kToleranceMetres);
  EXPECT_LT(full_joints, kToleranceMetres);
}

TEST(RigDriver, WorkspaceThatIsTooSmallOrMisalignedIsRejected) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  const std::size_t bytes = RigDriver::workspace_bytes(*loaded.rig, RigDriverOptions{});
  std::unique_ptr<std::uint8_t[]> storage(new std::uint8_t[bytes + 128]);
  std::uint8_t* base = storage.get() + (64 - reinterpret_cast<std::uintptr_t>(storage.get()) % 64);
  Result<RigDriver> small = RigDriver::create(*loaded.rig, {}, base, bytes - 1);
  ASSERT_FALSE(small.ok());
  EXPECT_EQ(small.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(small.status().message()).find("'workspace'"), std::string::npos);
  Result<RigDriver> shifted = RigDriver::create(*loaded.rig, {}, base + 4, bytes);
  ASSERT_FALSE(shifted.ok());
  EXPECT_NE(std::string(shifted.status().message()).find("aligned"), std::string::npos);
}

TEST(RigDriver, BadFrameArgumentsAreRejectedWithTheArgumentName) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  DriverWithWorkspace subject = make_driver(*loaded.rig);
  std::vector<float> pose(165, 0.0f);
  RigJoints joints;
  auto message_of = [&](const RigFrame& frame, RigJoints* out, float* vertices,
                        std::size_t capacity) {
    const Status status = subject.driver->pose(frame, out, vertices, capacity);
    EXPECT_EQ(status.code(), StatusCode::kInvalidArgument);
    return std::string(status.message());
  };
  RigFrame frame;
  EXPECT_NE(message_of(frame, &joints, subject.vertices.data(), subject.vertices.size())
                .find("'full_pose'"),
            std::string::npos);
  pose[7] = std::nanf("");
  frame.full_pose = pose.data();
  EXPECT_NE(message_of(frame, &joints, subject.vertices.data(), subject.vertices.size())
                .find("'full_pose'"),
            std::string::npos);
  pose[7] = 0.0f;
  frame.num_expression = 2;
  EXPECT_NE(message_of(frame, &joints, subject.vertices.data(), subject.vertices.size())
                .find("'expression'"),
            std::string::npos);
  frame.num_expression = 0;
  EXPECT_NE(
      message_of(frame, nullptr, subject.vertices.data(), subject.vertices.size()).find("'joints'"),
      std::string::npos);
  EXPECT_NE(message_of(frame, &joints, subject.vertices.data(), subject.vertices.size() - 3)
                .find("'vertices'"),
            std::string::npos);
  const float bad_beta = std::nanf("");
  EXPECT_NE(std::string(subject.driver->set_shape(&bad_beta, 1).message()).find("'betas'"),
            std::string::npos);
}

TEST(RigDriver, PosingAFrameDoesNotAllocate) {
  const testing::RandomRig random = testing::make_random_rig(RandomRigOptions{});
  testing::LoadedRig loaded = testing::load_rig(random.source);
  ASSERT_NE(loaded.rig, nullptr);
  DriverWithWorkspace subject = make_driver(*loaded.rig);
  const std::vector<float> pose = testing::random_full_pose(11, 1.0f);
  const std::vector<float> expression = testing::random_coefficients(12, 4, 1.0f);
  const std::vector<float> betas = testing::random_coefficients(13, 6, 1.0f);
  RigFrame frame;
  frame.full_pose = pose.data();
  frame.expression = expression.data();
  frame.num_expression = 4;
  RigJoints joints;
  Status shaped = Status::success();
  Status posed = Status::success();
  EXPECT_NO_HEAP_ALLOCATION(shaped = subject.driver->set_shape(betas.data(), 6);
                            posed = subject.driver->pose(frame, &joints, subject.vertices.data(),
                                                         subject.vertices.size()));
  ASSERT_TRUE(shaped.is_ok());
  ASSERT_TRUE(posed.is_ok());
  // The counter does see allocations (so the check above can fail).
  const test_support::AllocationCounter counter;
  std::vector<float> probe(RigDriver::vertex_floats(*loaded.rig, {}));
  volatile float* touched = probe.data();
  touched[0] = 1.0f;
  EXPECT_GT(counter.allocations(), 0u);
}

}  // namespace
}  // namespace t2mx::rig

namespace t2mx::rig {
namespace {

TEST(SkinningKernels, EveryCorrectivePathMatchesThePortableLoops) {
  int paths_checked = 0;
  for (const CorrectivePath path : {CorrectivePath::kAvx2F16c, CorrectivePath::kAvx512}) {
    if (!corrective_path_available(path)) continue;
    ++paths_checked;
    for (const int variant : {0, 1, 2, 3}) {
      testing::RandomRigOptions options;
      options.num_vertices = 100;  // supports of every size, partial last blocks included
      options.correctives_fp16 = variant % 2 == 1;
      options.dense_correctives = variant >= 2;  // consecutive blocks: the vector-add path
      const testing::RandomRig random = testing::make_random_rig(options);
      testing::LoadedRig loaded = testing::load_rig(random.source);
      ASSERT_NE(loaded.rig, nullptr);
      const float feature[9] = {0.3f, -0.2f, 0.1f, 0.05f, -0.4f, 0.2f, -0.1f, 0.15f, -0.25f};
      std::vector<float> fast(300, 0.0f), portable(300, 0.0f);
      for (int n = 0; n < loaded.rig->num_joint_correctives(); ++n) {
        add_joint_corrective_on(path, loaded.rig->joint_corrective(n), feature, fast.data(), 100);
        add_joint_corrective_on(CorrectivePath::kPortable, loaded.rig->joint_corrective(n), feature,
                                portable.data(), 100);
      }
      double largest = 0.0;
      for (std::size_t i = 0; i < fast.size(); ++i) {
        EXPECT_NEAR(fast[i], portable[i], 1e-6f) << i;
        largest = testing::worse_of(largest, std::fabs(fast[i]));
      }
      EXPECT_GT(largest, 1e-3);
    }
  }
  if (paths_checked == 0) GTEST_SKIP() << "no SIMD corrective path on this CPU";
}

}  // namespace
}  // namespace t2mx::rig
