// The export tests' rig fixture (see test_rig.h).
#include "tests/export/test_rig.h"

#include "runtime/motion/skeleton.h"

namespace t2mx::exporter::testing {

rig::RigSource test_rig_source(const ExportSkeleton& skeleton) {
  rig::RigSource r;
  r.name = "export_test_rig";
  r.provenance = "made by tests/export/test_rig.cc";
  const std::uint32_t joints = motion::kNumJoints;
  r.num_vertices = 2 * joints;
  for (std::uint32_t j = 0; j < joints; ++j) {
    const auto& p = skeleton.rest_positions[j];
    r.template_vertices.insert(r.template_vertices.end(), {p[0], p[1], p[2]});
    r.template_vertices.insert(r.template_vertices.end(), {p[0] + 0.02f, p[1], p[2] + 0.01f});
  }
  // Joint j = vertex 2j.
  r.joint_regressor.row_offsets.push_back(0);
  for (std::uint32_t j = 0; j < joints; ++j) {
    r.joint_regressor.columns.push_back(2 * j);
    r.joint_regressor.values.push_back(1.0f);
    r.joint_regressor.row_offsets.push_back(j + 1);
  }
  // Skin: vertex 2j -> 0.7 joint + 0.3 parent; 2j+1 -> joint; vertex 1 -> joints 0..4.
  auto& skin = r.skin_weights;
  skin.row_offsets.push_back(0);
  for (std::uint32_t v = 0; v < r.num_vertices; ++v) {
    std::uint32_t j = v / 2;
    int parent = motion::kSmplxParents[j];
    if (v == 1) {
      skin.columns.insert(skin.columns.end(), {0, 1, 2, 3, 4});
      skin.values.insert(skin.values.end(), {0.4f, 0.25f, 0.15f, 0.12f, 0.08f});
    } else if (v % 2 == 0 && parent >= 0) {
      skin.columns.insert(skin.columns.end(), {static_cast<std::uint32_t>(parent), j});
      skin.values.insert(skin.values.end(), {0.3f, 0.7f});
    } else {
      skin.columns.push_back(j);
      skin.values.push_back(1.0f);
    }
    skin.row_offsets.push_back(static_cast<std::uint32_t>(skin.columns.size()));
  }
  for (std::uint32_t j = 1; j < joints; ++j) {
    std::uint32_t parent = static_cast<std::uint32_t>(motion::kSmplxParents[j]);
    r.faces.insert(r.faces.end(), {2 * parent, 2 * j, 2 * j + 1});
  }
  // Shape: component 0 lifts everything 5 cm; component 1 stretches x by 1 %.
  r.shape.num_components = 2;
  for (std::uint32_t b = 0; b < 2; ++b) {
    for (std::uint32_t v = 0; v < r.num_vertices; ++v) {
      float x = r.template_vertices[v * 3];
      r.shape.deltas.insert(r.shape.deltas.end(),
                            {b == 1 ? 0.01f * x : 0.0f, b == 0 ? 0.05f : 0.0f, 0.0f});
    }
  }
  // Expression: head (joint 15) and jaw (joint 22) vertices.
  r.expression.num_components = 3;
  r.expression.component_names = {"smile", "frown", "open"};
  r.expression.vertices = {30, 31, 44, 45};
  for (std::uint32_t e = 0; e < 3; ++e) {
    for (std::uint32_t i = 0; i < 4; ++i) {
      r.expression.deltas.insert(
          r.expression.deltas.end(),
          {0.001f * static_cast<float>(e + 1), -0.002f * static_cast<float>(i), 0.003f});
    }
  }
  return r;
}

Status write_test_rig(const ExportSkeleton& skeleton, const std::string& path) {
  return rig::write_rig_file(test_rig_source(skeleton), path.c_str());
}

}  // namespace t2mx::exporter::testing
