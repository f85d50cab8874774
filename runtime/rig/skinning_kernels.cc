// Per-frame kernels of the rig (see skinning_kernels.h). The loops are written for the
// auto-vectoriser: planar corrective values are read with unit stride across vertices, and the
// scatter into the vertex array happens once per chunk.
#include "runtime/rig/skinning_kernels.h"

#include "runtime/rig/half.h"

#if defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define T2MX_RIG_MULTIVERSION \
  __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define T2MX_RIG_MULTIVERSION
#endif

namespace t2mx::rig {
namespace {

#if defined(__aarch64__)
// NEON converts halves in hardware (fcvtl); the compiler vectorises this.
inline float load_half(const std::uint16_t* values, std::uint32_t i) {
  __fp16 half;
  __builtin_memcpy(&half, values + i, sizeof half);
  return static_cast<float>(half);
}
#else
inline float load_half(const std::uint16_t* values, std::uint32_t i) {
  return half_to_float(values[i]);
}
#endif

inline float load_value(const float* values, std::uint32_t i) {
  return values[i];
}
inline float load_value(const std::uint16_t* values, std::uint32_t i) {
  return load_half(values, i);
}

// One chunk [begin, begin + count) of a joint's support: offsets into scratch, then scatter.
template <typename Value>
inline void corrective_chunk(const Value* __restrict values, std::uint32_t stride,
                             const std::uint32_t* __restrict support, std::uint32_t begin,
                             std::uint32_t count, const float* feature, float* __restrict scratch,
                             float* __restrict vertices) {
  for (int c = 0; c < 3; ++c) {
    float* __restrict offset = scratch + c * kCorrectiveChunk;
    for (std::uint32_t i = 0; i < count; ++i) offset[i] = 0.0f;
    for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
      const float weight = feature[e];
      const Value* __restrict plane = values + (c * kCorrectiveFeaturesPerJoint + e) * stride;
      for (std::uint32_t i = 0; i < count; ++i) offset[i] += weight * load_value(plane, begin + i);
    }
  }
  for (std::uint32_t i = 0; i < count; ++i) {
    float* vertex = vertices + support[begin + i] * 3;
    vertex[0] += scratch[i];
    vertex[1] += scratch[kCorrectiveChunk + i];
    vertex[2] += scratch[2 * kCorrectiveChunk + i];
  }
}

template <typename Value>
inline void corrective(const Value* values, const JointCorrectiveView& view, const float* feature,
                       float* scratch, float* vertices) {
  for (std::uint32_t begin = 0; begin < view.num_vertices; begin += kCorrectiveChunk) {
    const std::uint32_t left = view.num_vertices - begin;
    const std::uint32_t count = left < kCorrectiveChunk ? left : kCorrectiveChunk;
    corrective_chunk(values, view.num_vertices, view.vertices, begin, count, feature, scratch,
                     vertices);
  }
}

T2MX_RIG_MULTIVERSION
void corrective_f32(const JointCorrectiveView& view, const float* feature, float* scratch,
                    float* vertices) {
  corrective(view.values_f32, view, feature, scratch, vertices);
}

T2MX_RIG_MULTIVERSION
void corrective_f16(const JointCorrectiveView& view, const float* feature, float* scratch,
                    float* vertices) {
  corrective(view.values_f16, view, feature, scratch, vertices);
}

T2MX_RIG_MULTIVERSION
void add_dense_component(float weight, const float* __restrict deltas, std::uint32_t count,
                         float* __restrict vertices) {
  for (std::uint32_t i = 0; i < count; ++i) vertices[i] += weight * deltas[i];
}

}  // namespace

void add_blend_shapes(const BlendShapeView& basis, const float* coefficients,
                      std::uint32_t num_coefficients, float* vertices) {
  if (num_coefficients > basis.num_components) num_coefficients = basis.num_components;
  const std::uint32_t stride = basis.support_size * 3;
  for (std::uint32_t k = 0; k < num_coefficients; ++k) {
    const float weight = coefficients[k];
    if (weight == 0.0f) continue;
    const float* deltas = basis.deltas + static_cast<std::size_t>(k) * stride;
    if (basis.vertices == nullptr) {
      add_dense_component(weight, deltas, stride, vertices);
      continue;
    }
    for (std::uint32_t i = 0; i < basis.support_size; ++i) {
      float* vertex = vertices + basis.vertices[i] * 3;
      vertex[0] += weight * deltas[i * 3 + 0];
      vertex[1] += weight * deltas[i * 3 + 1];
      vertex[2] += weight * deltas[i * 3 + 2];
    }
  }
}

bool pose_feature(const float rotation[9], float feature[kCorrectiveFeaturesPerJoint]) {
  bool moved = false;
  for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
    feature[e] = rotation[e] - ((e % 4 == 0) ? 1.0f : 0.0f);
    moved = moved || feature[e] != 0.0f;
  }
  return moved;
}

void add_joint_corrective(const JointCorrectiveView& corrective,
                          const float feature[kCorrectiveFeaturesPerJoint], float* scratch,
                          float* vertices) {
  if (corrective.values_f16 != nullptr) {
    corrective_f16(corrective, feature, scratch, vertices);
  } else {
    corrective_f32(corrective, feature, scratch, vertices);
  }
}

void linear_blend_skinning(const SparseRowsView& weights,
                           const float transforms[motion::kNumJoints][16], const float* rest,
                           std::uint32_t num_vertices, float* out) {
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    float blended[12] = {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f};
    for (std::uint32_t n = weights.row_offsets[v]; n < weights.row_offsets[v + 1]; ++n) {
      const float weight = weights.values[n];
      const float* a = transforms[weights.columns[n]];
      for (int i = 0; i < 12; ++i) blended[i] += weight * a[i];
    }
    const float x = rest[v * 3 + 0];
    const float y = rest[v * 3 + 1];
    const float z = rest[v * 3 + 2];
    out[v * 3 + 0] = blended[0] * x + blended[1] * y + blended[2] * z + blended[3];
    out[v * 3 + 1] = blended[4] * x + blended[5] * y + blended[6] * z + blended[7];
    out[v * 3 + 2] = blended[8] * x + blended[9] * y + blended[10] * z + blended[11];
  }
}

}  // namespace t2mx::rig
