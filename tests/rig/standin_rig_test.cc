// The license-free stand-in rig: the generator's rig passes the loader, has SMPL-X's 55 joints
// with hands and face, named shape and expression blend shapes that do what their names say,
// outward-facing closed capsules, and the shipped assets/standin.t2mxrig is the generator's output.
#include "converter/rig/standin_rig.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"
#include "runtime/rig/rig_driver.h"
#include "schemas/t2mx_rig_generated.h"
#include "tests/rig/random_rig.h"

namespace t2mx::rig {
namespace {

std::string shipped_rig_path() {
  const char* root = std::getenv("T2MX_SOURCE_DIR");
  return std::string(root != nullptr ? root : ".") + "/assets/standin.t2mxrig";
}

std::vector<std::string> names_of(
    const flatbuffers::Vector<flatbuffers::Offset<flatbuffers::String>>* names) {
  std::vector<std::string> out;
  if (names != nullptr) {
    for (const auto* name : *names) out.push_back(name->str());
  }
  return out;
}

class StandinRig : public ::testing::Test {
 protected:
  void SetUp() override {
    source_ = converter::make_standin_rig();
    loaded_ = testing::load_rig(source_);
    ASSERT_NE(loaded_.rig, nullptr) << verify_rig_bytes(build_rig_file(source_)).message();
  }
  const Rig& rig() const { return *loaded_.rig; }

  RigSource source_;
  testing::LoadedRig loaded_;
};

TEST_F(StandinRig, IsASmallSmplxTopologyRigWithHandsAndFace) {
  EXPECT_GE(rig().num_vertices(), 2000u);
  EXPECT_LE(rig().num_vertices(), 8000u);
  ASSERT_EQ(rig().file().joint_parents()->size(), 55u);
  ASSERT_EQ(rig().file().joint_names()->size(), 55u);
  EXPECT_EQ(rig().file().joint_names()->Get(37)->str(), "left_thumb1");
  // Every joint, each finger segment, the jaw and the eyes included, moves some vertex.
  std::set<std::uint32_t> skinned;
  const SparseRowsView& weights = rig().skin_weights();
  for (std::uint32_t v = 0; v < rig().num_vertices(); ++v) {
    double sum = 0.0;
    for (std::uint32_t n = weights.row_offsets[v]; n < weights.row_offsets[v + 1]; ++n) {
      if (weights.values[n] > 0.4f) skinned.insert(weights.columns[n]);
      sum += weights.values[n];
    }
    ASSERT_NEAR(sum, 1.0, 1e-6) << "vertex " << v;
  }
  EXPECT_EQ(skinned.size(), 55u);
  EXPECT_EQ(names_of(rig().file().expression()->component_names()),
            (std::vector<std::string>{"smile", "frown", "jaw_open", "brows_up", "eyes_closed"}));
  EXPECT_EQ(names_of(rig().file().shape()->component_names()),
            (std::vector<std::string>{"height", "girth", "shoulder_width"}));
  EXPECT_NE(rig().expression().vertices, nullptr);  // the face basis touches the face only
  EXPECT_LT(rig().expression().support_size, rig().num_vertices() / 4);
}

TEST_F(StandinRig, RestSkeletonHasHumanProportionsAndMirrorSymmetry) {
  const motion::Skeleton skeleton = rig().rest_skeleton();
  const auto& j = skeleton.rest_joints;
  EXPECT_NEAR(j[15][1], 1.58, 1e-4);  // head joint, on a 1.75 m body
  EXPECT_GT(j[23][2], j[15][2]);      // eyes in front of the head joint
  EXPECT_GT(j[20][0], 0.6);           // left wrist at +X (T-pose)
  for (int joint = 0; joint < motion::kNumJoints; ++joint) {
    const char* name = motion::kSmplxJointNames[joint];
    if (std::string(name).rfind("left_", 0) != 0) continue;
    const int right = motion::find_joint(("right_" + std::string(name + 5)).c_str());
    ASSERT_GE(right, 0);
    EXPECT_NEAR(j[right][0], -j[joint][0], 1e-5) << name;
    EXPECT_NEAR(j[right][1], j[joint][1], 1e-5) << name;
    EXPECT_NEAR(j[right][2], j[joint][2], 1e-5) << name;
  }
  float lowest = 10.0f, highest = -10.0f;
  for (std::uint32_t v = 0; v < rig().num_vertices(); ++v) {
    lowest = -testing::worse_of(-lowest, -rig().template_vertices()[v * 3 + 1]);
    highest = testing::worse_of(highest, rig().template_vertices()[v * 3 + 1]);
  }
  EXPECT_NEAR(lowest, 0.0f, 0.02f);    // feet on the floor
  EXPECT_NEAR(highest, 1.77f, 0.03f);  // top of the head
}

TEST_F(StandinRig, EveryCapsuleIsClosedAndFacesOutwards) {
  // Union-find over the triangles gives the separate capsules; a closed surface whose triangles
  // wind counter-clockwise seen from outside encloses a positive signed volume, and every edge
  // of it is used once in each direction.
  const float* p = rig().template_vertices();
  const std::uint32_t* faces = rig().faces();
  std::vector<std::uint32_t> root(rig().num_vertices());
  for (std::uint32_t v = 0; v < root.size(); ++v) root[v] = v;
  auto find = [&](std::uint32_t v) {
    while (root[v] != v) v = root[v] = root[root[v]];
    return v;
  };
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::uint32_t f = 0; f < rig().num_faces(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = faces[f * 3 + k], b = faces[f * 3 + (k + 1) % 3];
      root[find(a)] = find(b);
      EXPECT_TRUE(edges.insert({a, b}).second) << "edge used twice the same way";
    }
  }
  for (const auto& edge : edges) {
    ASSERT_EQ(edges.count({edge.second, edge.first}), 1u) << "open edge";
  }
  std::map<std::uint32_t, double> volume;
  for (std::uint32_t f = 0; f < rig().num_faces(); ++f) {
    const float* a = p + faces[f * 3] * 3;
    const float* b = p + faces[f * 3 + 1] * 3;
    const float* c = p + faces[f * 3 + 2] * 3;
    volume[find(faces[f * 3])] +=
        (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0])) /
        6.0;
  }
  EXPECT_GE(volume.size(), 55u);  // a capsule per bone (fingertips and toes too) plus the eyes
  for (const auto& [component, enclosed] : volume) EXPECT_GT(enclosed, 0.0) << component;
}

TEST_F(StandinRig, BlendShapesDoWhatTheirNamesSay) {
  const std::size_t bytes = RigDriver::workspace_bytes(rig(), {});
  std::vector<std::uint64_t> storage(bytes / 8 + 8);
  auto* base = reinterpret_cast<std::uint8_t*>(storage.data());
  base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
  Result<RigDriver> driver = RigDriver::create(rig(), {}, base, bytes);
  ASSERT_TRUE(driver.ok());
  const std::vector<float> pose(165, 0.0f);
  std::vector<float> neutral(RigDriver::vertex_floats(rig(), {}));
  std::vector<float> moved(neutral.size());
  RigJoints neutral_joints, moved_joints;
  RigFrame frame;
  frame.full_pose = pose.data();
  ASSERT_TRUE(driver->pose(frame, &neutral_joints, neutral.data(), neutral.size()).is_ok());

  // height: taller body, head joint higher by about 8 % of its height.
  const float tall = 1.0f;
  ASSERT_TRUE(driver->set_shape(&tall, 1).is_ok());
  ASSERT_TRUE(driver->pose(frame, &moved_joints, moved.data(), moved.size()).is_ok());
  EXPECT_NEAR(moved_joints.world_positions[15][1] - neutral_joints.world_positions[15][1],
              0.08 * 1.58, 1e-3);
  ASSERT_TRUE(driver->set_shape(nullptr, 0).is_ok());

  // smile lifts the mouth corners and moves no vertex below the neck.
  const float smile[1] = {1.0f};
  frame.expression = smile;
  frame.num_expression = 1;
  ASSERT_TRUE(driver->pose(frame, &moved_joints, moved.data(), moved.size()).is_ok());
  float highest_lift = 0.0f;
  for (std::size_t v = 0; v < neutral.size() / 3; ++v) {
    const float lift = moved[v * 3 + 1] - neutral[v * 3 + 1];
    highest_lift = testing::worse_of(highest_lift, lift);
    if (neutral[v * 3 + 1] < 1.47f) {
      ASSERT_EQ(lift, 0.0f) << v;
    }
  }
  EXPECT_GT(highest_lift, 0.005f);

  // eyes_closed flattens the eyes: their vertical extent shrinks.
  const float eyes_closed[5] = {0, 0, 0, 0, 1.0f};
  frame.expression = eyes_closed;
  frame.num_expression = 5;
  ASSERT_TRUE(driver->pose(frame, &moved_joints, moved.data(), moved.size()).is_ok());
  const SparseRowsView& w = rig().skin_weights();
  float open_extent = 0.0f, closed_extent = 0.0f;
  const float eye_y = neutral_joints.world_positions[motion::kLeftEyeJoint][1];
  for (std::uint32_t v = 0; v < rig().num_vertices(); ++v) {
    if (w.columns[w.row_offsets[v]] != motion::kLeftEyeJoint) continue;
    open_extent = testing::worse_of(open_extent, std::fabs(neutral[v * 3 + 1] - eye_y));
    closed_extent = testing::worse_of(closed_extent, std::fabs(moved[v * 3 + 1] - eye_y));
  }
  EXPECT_GT(open_extent, 0.01f);
  EXPECT_LT(closed_extent, 0.3f * open_extent);
}

TEST_F(StandinRig, ShippedAssetIsTheGeneratorsOutput) {
  Result<Rig> shipped = Rig::open(shipped_rig_path().c_str());
  ASSERT_TRUE(shipped.ok()) << shipped.status().message();
  ASSERT_EQ(shipped->num_vertices(), rig().num_vertices());
  ASSERT_EQ(shipped->num_faces(), rig().num_faces());
  for (std::uint32_t i = 0; i < rig().num_vertices() * 3; ++i) {
    ASSERT_NEAR(shipped->template_vertices()[i], rig().template_vertices()[i], 1e-6) << i;
  }
  for (std::uint32_t i = 0; i < rig().num_faces() * 3; ++i) {
    ASSERT_EQ(shipped->faces()[i], rig().faces()[i]) << i;
  }
  EXPECT_EQ(shipped->expression().num_components, 5u);
  EXPECT_EQ(shipped->num_joint_correctives(), 0);
}

}  // namespace
}  // namespace t2mx::rig
