// Fixture makers shared by the export tests.
#include "tests/export/fixtures.h"

#include <cmath>
#include <random>

#include "runtime/motion/rotation.h"
#include "runtime/motion/skeleton.h"

namespace t2mx::exporter::testing {

ExportSkeleton smplx_like_skeleton() {
  ExportSkeleton s;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.2f, 0.2f);
  for (int j = 0; j < motion::kNumJoints; ++j) {
    s.names.push_back(motion::kSmplxJointNames[j]);
    s.parents.push_back(motion::kSmplxParents[j]);
    std::array<float, 3> p = {u(rng), 0.9f + u(rng), u(rng)};
    if (j > 0) {
      const auto& parent = s.rest_positions[static_cast<std::size_t>(motion::kSmplxParents[j])];
      p = {parent[0] + u(rng) * 0.5f, parent[1] + u(rng), parent[2] + u(rng) * 0.5f};
    }
    s.rest_positions.push_back(p);
  }
  return s;
}

ExportAnimation random_animation(const ExportSkeleton& s, int frames) {
  ExportAnimation a;
  a.fps = 30.0f;
  a.num_frames = frames;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.5f, 1.5f);
  std::size_t n = s.names.size();
  a.local_rotations.resize(static_cast<std::size_t>(frames) * n * 9);
  a.root_translations.resize(static_cast<std::size_t>(frames) * 3);
  for (int f = 0; f < frames; ++f) {
    for (std::size_t j = 0; j < n; ++j) {
      float aa[3] = {u(rng), u(rng), u(rng)};
      if (f == 1 && j == 2) {  // gimbal lock of Z/X/Y: x = +90 degrees
        aa[0] = static_cast<float>(M_PI / 2);
        aa[1] = aa[2] = 0.0f;
      }
      motion::axis_angle_to_matrix(aa,
                                   &a.local_rotations[(static_cast<std::size_t>(f) * n + j) * 9]);
    }
    for (int k = 0; k < 3; ++k)
      a.root_translations[static_cast<std::size_t>(f) * 3 + static_cast<std::size_t>(k)] = u(rng);
  }
  return a;
}

ExportMesh bone_triangle_mesh(const ExportSkeleton& s, int num_targets, int num_frames) {
  ExportMesh m;
  std::size_t n = s.names.size();
  for (std::size_t j = 1; j < n; ++j) {
    const auto& a = s.rest_positions[static_cast<std::size_t>(s.parents[j])];
    const auto& b = s.rest_positions[j];
    std::uint32_t base = static_cast<std::uint32_t>(m.num_vertices());
    const float side[3] = {0.02f, 0.0f, 0.01f};
    for (int v = 0; v < 3; ++v) {
      for (std::size_t k = 0; k < 3; ++k) {
        float p = v == 0 ? a[k] : v == 1 ? 0.5f * (a[k] + b[k]) + side[k] : b[k];
        m.positions.push_back(p);
      }
    }
    m.indices.insert(m.indices.end(), {base, base + 1, base + 2});
    std::uint16_t parent = static_cast<std::uint16_t>(s.parents[j]);
    std::uint16_t self = static_cast<std::uint16_t>(j);
    m.joints.insert(m.joints.end(), {parent, 0, 0, 0, self, parent, 0, 0, self, self, 0, 0});
    // The last vertex lists its joint twice (merged on export).
    m.weights.insert(m.weights.end(), {1, 0, 0, 0, 0.6f, 0.4f, 0, 0, 0.5f, 0.5f, 0, 0});
  }
  for (int t = 0; t < num_targets; ++t) {
    ExportMorphTarget target;
    target.name = "expression" + std::to_string(t);
    target.deltas.resize(m.positions.size());
    for (std::size_t i = 0; i < target.deltas.size(); ++i) {
      target.deltas[i] =
          0.001f * static_cast<float>((i * 13 + static_cast<std::size_t>(t) * 7) % 11) - 0.005f;
    }
    m.morph_targets.push_back(target);
  }
  for (int f = 0; f < num_frames; ++f) {
    for (int t = 0; t < num_targets; ++t)
      m.morph_weights.push_back(0.1f * static_cast<float>(f) - 0.2f * static_cast<float>(t));
  }
  return m;
}

}  // namespace t2mx::exporter::testing
