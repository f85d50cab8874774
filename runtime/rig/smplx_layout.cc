// Dense SMPL-X layouts -> .t2mxrig layouts (see smplx_layout.h).
#include "runtime/rig/smplx_layout.h"

#include <cmath>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"

namespace t2mx::rig {

SparseRowsSource sparse_rows_from_dense(const float* dense, std::uint32_t rows,
                                        std::uint32_t columns, float drop) {
  SparseRowsSource out;
  out.row_offsets.reserve(rows + 1);
  out.row_offsets.push_back(0);
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < columns; ++c) {
      const float value = dense[static_cast<std::size_t>(r) * columns + c];
      if (std::fabs(value) > drop) {
        out.columns.push_back(c);
        out.values.push_back(value);
      }
    }
    out.row_offsets.push_back(static_cast<std::uint32_t>(out.columns.size()));
  }
  return out;
}

BlendShapesSource blend_shapes_from_smplx(const float* shapedirs, std::uint32_t num_vertices,
                                          std::uint32_t total_components, std::uint32_t first,
                                          std::uint32_t count) {
  BlendShapesSource out;
  out.num_components = count;
  if (count == 0) return out;
  auto at = [&](std::uint32_t v, int c, std::uint32_t k) {
    return shapedirs[(static_cast<std::size_t>(v) * 3 + c) * total_components + first + k];
  };
  std::vector<std::uint32_t> support;
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    bool moved = false;
    for (std::uint32_t k = 0; k < count && !moved; ++k) {
      moved = at(v, 0, k) != 0.0f || at(v, 1, k) != 0.0f || at(v, 2, k) != 0.0f;
    }
    if (moved) support.push_back(v);
  }
  if (support.size() * 10 >= static_cast<std::size_t>(num_vertices) * 9) {
    support.clear();
    for (std::uint32_t v = 0; v < num_vertices; ++v) support.push_back(v);
  } else {
    out.vertices = support;
  }
  out.deltas.reserve(static_cast<std::size_t>(count) * support.size() * 3);
  for (std::uint32_t k = 0; k < count; ++k) {
    for (std::uint32_t v : support) {
      for (int c = 0; c < 3; ++c) out.deltas.push_back(at(v, c, k));
    }
  }
  return out;
}

std::vector<JointCorrectiveSource> correctives_from_posedirs(const float* posedirs,
                                                             std::uint32_t num_vertices,
                                                             float drop_threshold) {
  constexpr int kFeatures = (motion::kNumJoints - 1) * kCorrectiveFeaturesPerJoint;  // 486
  std::vector<JointCorrectiveSource> out;
  for (int joint = 1; joint < motion::kNumJoints; ++joint) {
    auto at = [&](std::uint32_t v, int c, int e) {
      return posedirs[(static_cast<std::size_t>(v) * 3 + c) * kFeatures +
                      (joint - 1) * kCorrectiveFeaturesPerJoint + e];
    };
    JointCorrectiveSource corrective;
    corrective.joint = joint;
    for (std::uint32_t v = 0; v < num_vertices; ++v) {
      float largest = 0.0f;
      for (int c = 0; c < 3; ++c) {
        for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
          largest = std::fmax(largest, std::fabs(at(v, c, e)));
        }
      }
      if (largest > drop_threshold) corrective.vertices.push_back(v);
    }
    if (corrective.vertices.empty()) continue;
    const std::size_t support = corrective.vertices.size();
    corrective.values.resize(support * kCorrectiveValuesPerVertex);
    for (int c = 0; c < 3; ++c) {
      for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
        float* plane = corrective.values.data() + (c * kCorrectiveFeaturesPerJoint + e) * support;
        for (std::size_t i = 0; i < support; ++i) plane[i] = at(corrective.vertices[i], c, e);
      }
    }
    out.push_back(std::move(corrective));
  }
  return out;
}

}  // namespace t2mx::rig
