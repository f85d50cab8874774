// glTF binary: the Khronos validator reports 0 errors for a skinned, animated mesh with
// morph targets (and for a skeleton alone), and the fields read back out of the file
// (joint tree, inverse bind matrices, mesh, keys, rotations, root translation, morph
// weights) equal the inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/export/gltf.h"
#include "runtime/motion/rotation.h"
#include "tests/export/fixtures.h"
#include "tests/export/gltf_validator.h"
#include "tests/export/host_programs.h"
#include "tests/support/scratch_files.h"

namespace t2mx::exporter {
namespace {

float f(const std::string& s) {
  return std::strtof(s.c_str(), nullptr);
}

TEST(Gltf, SkinnedAnimatedMeshWithMorphTargetsPassesTheValidatorAndReadsBackEqual) {
  std::string why;
  if (!testing::validator_available(&why)) GTEST_SKIP() << why;
  const int frames = 4, targets = 3;
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, frames);
  ExportMesh mesh = testing::bone_triangle_mesh(skeleton, targets, frames);
  std::string path = test_support::scratch_path("avatar.glb");
  Status written = write_glb_file(path.c_str(), skeleton, animation, &mesh);
  ASSERT_TRUE(written.is_ok()) << written.message();

  testing::ValidatorReport report = testing::validate_glb(path);
  ASSERT_EQ(report.exit_code, 0) << report.raw;
  EXPECT_EQ(report.number("numErrors"), 0) << report.raw;
  EXPECT_EQ(report.number("numWarnings"), 0) << report.raw;

  auto joints = report.all("joint");
  ASSERT_EQ(joints.size(), 55u) << report.raw;
  auto ibms = report.all("ibm");
  ASSERT_EQ(ibms.size(), 55u);
  for (std::size_t j = 0; j < 55; ++j) {
    SCOPED_TRACE(skeleton.names[j]);
    ASSERT_EQ(joints[j].size(), 6u);
    EXPECT_EQ(joints[j][2], skeleton.names[j]);
    int parent = skeleton.parents[j];
    for (std::size_t k = 0; k < 3; ++k) {
      float expected =
          skeleton.rest_positions[j][k] -
          (parent < 0 ? 0.0f : skeleton.rest_positions[static_cast<std::size_t>(parent)][k]);
      EXPECT_NEAR(f(joints[j][3 + k]), expected, 1e-6f);
      EXPECT_NEAR(f(ibms[j][2 + k]), -skeleton.rest_positions[j][k], 1e-6f);
    }
  }
  auto mesh_line = report.all("mesh");
  ASSERT_EQ(mesh_line.size(), 1u);
  EXPECT_EQ(mesh_line[0][1], std::to_string(mesh.num_vertices()));
  EXPECT_EQ(mesh_line[0][2], std::to_string(mesh.indices.size()));
  ASSERT_EQ(mesh_line[0].size(), 4u + targets);
  EXPECT_EQ(mesh_line[0][4], "expression0");
  EXPECT_EQ(mesh_line[0][6], "expression2");
  for (const auto& p : report.all("position")) {
    std::size_t i = static_cast<std::size_t>(std::atoi(p[1].c_str()));
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(f(p[2 + k]), mesh.positions[i * 3 + k]);
  }

  auto keys = report.all("keys");
  ASSERT_EQ(keys.size(), 1u);
  EXPECT_EQ(keys[0][1], std::to_string(frames));
  EXPECT_NEAR(f(keys[0][2]), (frames - 1) / 30.0f, 1e-6f);

  auto rotations = report.all("rotation");
  ASSERT_EQ(rotations.size(), 55u * frames);
  for (const auto& r : rotations) {
    std::size_t node = static_cast<std::size_t>(std::atoi(r[1].c_str()));
    std::size_t frame = static_cast<std::size_t>(std::atoi(r[2].c_str()));
    motion::Quat q{f(r[6]), f(r[3]), f(r[4]), f(r[5])};
    float m[9];
    motion::quat_to_matrix(q, m);
    EXPECT_LT(
        motion::rotation_angle_between(m, &animation.local_rotations[(frame * 55 + node) * 9]),
        1e-4f)
        << "node " << node << " frame " << frame;
  }
  auto translations = report.all("translation");
  ASSERT_EQ(translations.size(), static_cast<std::size_t>(frames));
  for (const auto& t : translations) {
    EXPECT_EQ(t[1], "0");
    std::size_t frame = static_cast<std::size_t>(std::atoi(t[2].c_str()));
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(f(t[3 + k]),
                  skeleton.rest_positions[0][k] + animation.root_translations[frame * 3 + k],
                  1e-6f);
    }
  }
  auto weights = report.all("weights");
  ASSERT_EQ(weights.size(), static_cast<std::size_t>(frames));
  for (const auto& w : weights) {
    std::size_t frame = static_cast<std::size_t>(std::atoi(w[1].c_str()));
    ASSERT_EQ(w.size(), 2u + targets);
    for (std::size_t t = 0; t < static_cast<std::size_t>(targets); ++t) {
      EXPECT_EQ(f(w[2 + t]), mesh.morph_weights[frame * targets + t]);
    }
  }
}

TEST(Gltf, SkeletonOnlyAnimationPassesTheValidator) {
  std::string why;
  if (!testing::validator_available(&why)) GTEST_SKIP() << why;
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, 1);
  std::string path = test_support::scratch_path("skeleton.glb");
  ASSERT_TRUE(write_glb_file(path.c_str(), skeleton, animation, nullptr).is_ok());
  testing::ValidatorReport report = testing::validate_glb(path);
  ASSERT_EQ(report.exit_code, 0) << report.raw;
  EXPECT_EQ(report.number("numErrors"), 0) << report.raw;
  EXPECT_EQ(report.all("joint").size(), 55u);
  EXPECT_EQ(report.all("rotation").size(), 55u);
}

TEST(Gltf, BrokenMeshIsRefusedNamingTheField) {
  ExportSkeleton skeleton = testing::smplx_like_skeleton();
  ExportAnimation animation = testing::random_animation(skeleton, 2);
  ExportMesh mesh = testing::bone_triangle_mesh(skeleton, 2, 2);
  mesh.weights[4 * 5 + 1] = 0.9f;  // vertex 5 no longer sums to 1
  auto r = make_glb(skeleton, animation, &mesh);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(std::string(r.status().message()).find("mesh weights: vertex 5"), std::string::npos)
      << r.status().message();
  mesh = testing::bone_triangle_mesh(skeleton, 2, 2);
  mesh.indices[7] = 100000;
  auto r2 = make_glb(skeleton, animation, &mesh);
  ASSERT_FALSE(r2.ok());
  EXPECT_NE(std::string(r2.status().message()).find("mesh indices[7]"), std::string::npos)
      << r2.status().message();
  mesh = testing::bone_triangle_mesh(skeleton, 2, 3);  // weights for 3 frames, animation has 2
  auto r3 = make_glb(skeleton, animation, &mesh);
  ASSERT_FALSE(r3.ok());
  EXPECT_NE(std::string(r3.status().message()).find("morph_weights"), std::string::npos)
      << r3.status().message();
}

TEST(Gltf, ComputedNormalsAreUnitAndFaceTheWindingSide) {
  std::vector<float> positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 5, 5, 5};
  std::vector<std::uint32_t> indices = {0, 1, 2};
  std::vector<float> n = compute_vertex_normals(positions, indices);
  ASSERT_EQ(n.size(), 12u);
  for (int v = 0; v < 3; ++v) {
    EXPECT_FLOAT_EQ(n[static_cast<std::size_t>(v) * 3 + 2],
                    1.0f);  // counter-clockwise in XY faces +Z
  }
  EXPECT_FLOAT_EQ(n[10], 1.0f);  // the unused vertex gets +Y
}

}  // namespace
}  // namespace t2mx::exporter
