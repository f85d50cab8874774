// Per-frame kernels of the rig (see skinning_kernels.h). The loops are written for the
// auto-vectoriser: corrective values are read front to back in blocks of 16 vertices, SIMD
// across the vertices of a block, and added into planar (x, y, z) offsets, as whole vectors
// when a block's vertices are consecutive.
#include "runtime/rig/skinning_kernels.h"

#include "runtime/core/half.h"
#include "runtime/kernels/cpu_features.h"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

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

// One joint's correctives: per block of 16 vertices, 27 rows of 16 values, in file order. The
// lane loops have a constant trip count, so they become whole SIMD registers.
// True when a full block's 16 support vertices are consecutive (the support is strictly
// increasing, so first and last tell): then its offsets are added as whole vectors.
inline bool block_is_consecutive(const std::uint32_t* support, std::uint32_t first,
                                 std::uint32_t count) {
  return count == kCorrectiveBlock &&
         support[first + kCorrectiveBlock - 1] - support[first] == kCorrectiveBlock - 1;
}

// Block b of a joint's corrective, shared by every path (portable, AVX2, AVX-512): its 27 rows
// of values, its first entry of view.vertices, how many vertices it holds (16, or fewer in
// the last block), and whether they are consecutive.
template <typename Value>
struct CorrectiveBlock {
  const Value* values;
  std::uint32_t first;
  std::uint32_t count;
  bool consecutive;
};

inline std::uint32_t corrective_block_count(const JointCorrectiveView& view) {
  return (view.num_vertices + kCorrectiveBlock - 1) / kCorrectiveBlock;
}

template <typename Value>
inline CorrectiveBlock<Value> corrective_block(const JointCorrectiveView& view, const Value* values,
                                               std::uint32_t b) {
  const std::uint32_t first = b * kCorrectiveBlock;
  const std::uint32_t left = view.num_vertices - first;
  const std::uint32_t count = left < kCorrectiveBlock ? left : kCorrectiveBlock;
  return {values + std::size_t{b} * kCorrectiveValuesPerVertex * kCorrectiveBlock, first, count,
          block_is_consecutive(view.vertices, first, count)};
}

// Adds a block's planar offsets (lanes [0, count)) into `offsets` vertex by vertex: the way
// for a block whose vertices are not consecutive.
inline void scatter_block_offsets(const JointCorrectiveView& view, std::uint32_t first,
                                  std::uint32_t count, const float (*offset)[kCorrectiveBlock],
                                  float* offsets, std::uint32_t num_vertices) {
  for (std::uint32_t lane = 0; lane < count; ++lane) {
    const std::uint32_t vertex = view.vertices[first + lane];
    offsets[vertex] += offset[0][lane];
    offsets[num_vertices + vertex] += offset[1][lane];
    offsets[2 * std::size_t{num_vertices} + vertex] += offset[2][lane];
  }
}

template <typename Value>
inline void corrective_blocks(const JointCorrectiveView& view, const Value* __restrict values,
                              const float* feature, float* __restrict offsets,
                              std::uint32_t num_vertices) {
  const std::uint32_t blocks = corrective_block_count(view);
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const CorrectiveBlock<Value> span = corrective_block(view, values, b);
    const Value* __restrict block = span.values;
    float offset[3][kCorrectiveBlock];
    for (int c = 0; c < 3; ++c) {
      for (std::uint32_t lane = 0; lane < kCorrectiveBlock; ++lane) offset[c][lane] = 0.0f;
      for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
        const float weight = feature[e];
        const Value* __restrict row =
            block + (c * kCorrectiveFeaturesPerJoint + e) * kCorrectiveBlock;
        for (std::uint32_t lane = 0; lane < kCorrectiveBlock; ++lane) {
          offset[c][lane] += weight * load_value(row, lane);
        }
      }
    }
    if (span.consecutive) {
      const std::uint32_t start = view.vertices[span.first];
      for (int c = 0; c < 3; ++c) {
        float* __restrict row = offsets + static_cast<std::size_t>(c) * num_vertices + start;
        for (std::uint32_t lane = 0; lane < kCorrectiveBlock; ++lane) row[lane] += offset[c][lane];
      }
      continue;
    }
    scatter_block_offsets(view, span.first, span.count, offset, offsets, num_vertices);
  }
}

T2MX_RIG_MULTIVERSION
void corrective_f32(const JointCorrectiveView& view, const float* feature, float* offsets,
                    std::uint32_t num_vertices) {
  corrective_blocks(view, view.values_f32, feature, offsets, num_vertices);
}

T2MX_RIG_MULTIVERSION
void corrective_f16(const JointCorrectiveView& view, const float* feature, float* offsets,
                    std::uint32_t num_vertices) {
  corrective_blocks(view, view.values_f16, feature, offsets, num_vertices);
}

#if defined(__x86_64__)
// x86 with AVX2, FMA and F16C (any x86-64-v3 CPU): the block loop with intrinsics, halves
// converted in hardware, 8 per instruction (the portable bit arithmetic costs about ten
// instructions per value). Chosen at run time when the CPU has them.
__attribute__((target("avx2,fma,f16c"))) inline __m256 load8(const float* row) {
  return _mm256_load_ps(row);
}
__attribute__((target("avx2,fma,f16c"))) inline __m256 load8(const std::uint16_t* row) {
  return _mm256_cvtph_ps(_mm_load_si128(reinterpret_cast<const __m128i*>(row)));
}

template <typename Value>
__attribute__((target("avx2,fma,f16c"))) void corrective_avx2(const JointCorrectiveView& view,
                                                              const Value* values,
                                                              const float* feature, float* offsets,
                                                              std::uint32_t num_vertices) {
  const std::uint32_t blocks = corrective_block_count(view);
  __m256 weight[kCorrectiveFeaturesPerJoint];
  for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) weight[e] = _mm256_set1_ps(feature[e]);
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const CorrectiveBlock<Value> span = corrective_block(view, values, b);
    const Value* block = span.values;
    alignas(32) float offset[3][kCorrectiveBlock];
    for (int c = 0; c < 3; ++c) {
      __m256 low = _mm256_setzero_ps(), high = _mm256_setzero_ps();
      for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
        const Value* row = block + (c * kCorrectiveFeaturesPerJoint + e) * kCorrectiveBlock;
        low = _mm256_fmadd_ps(weight[e], load8(row), low);
        high = _mm256_fmadd_ps(weight[e], load8(row + 8), high);
      }
      if (span.consecutive) {
        float* target =
            offsets + static_cast<std::size_t>(c) * num_vertices + view.vertices[span.first];
        _mm256_storeu_ps(target, _mm256_add_ps(_mm256_loadu_ps(target), low));
        _mm256_storeu_ps(target + 8, _mm256_add_ps(_mm256_loadu_ps(target + 8), high));
      } else {
        _mm256_store_ps(offset[c], low);
        _mm256_store_ps(offset[c] + 8, high);
      }
    }
    if (span.consecutive) continue;
    scatter_block_offsets(view, span.first, span.count, offset, offsets, num_vertices);
  }
}

// AVX-512: one 16-lane register per row of a block (the block width), so a block costs
// 27 conversions and 27 FMAs.
__attribute__((target("avx512f"))) inline __m512 load16(const float* row) {
  return _mm512_load_ps(row);
}
__attribute__((target("avx512f"))) inline __m512 load16(const std::uint16_t* row) {
  // maskz with all lanes: the unmasked form trips GCC 12's maybe-uninitialized in its own header.
  return _mm512_maskz_cvtph_ps(0xFFFF, _mm256_load_si256(reinterpret_cast<const __m256i*>(row)));
}

template <typename Value>
__attribute__((target("avx512f"))) void corrective_avx512(const JointCorrectiveView& view,
                                                          const Value* values, const float* feature,
                                                          float* offsets,
                                                          std::uint32_t num_vertices) {
  const std::uint32_t blocks = corrective_block_count(view);
  __m512 weight[kCorrectiveFeaturesPerJoint];
  for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) weight[e] = _mm512_set1_ps(feature[e]);
  for (std::uint32_t b = 0; b < blocks; ++b) {
    const CorrectiveBlock<Value> span = corrective_block(view, values, b);
    const Value* block = span.values;
    alignas(64) float offset[3][kCorrectiveBlock];
    for (int c = 0; c < 3; ++c) {
      __m512 sum = _mm512_setzero_ps();
      for (int e = 0; e < kCorrectiveFeaturesPerJoint; ++e) {
        sum = _mm512_fmadd_ps(
            weight[e], load16(block + (c * kCorrectiveFeaturesPerJoint + e) * kCorrectiveBlock),
            sum);
      }
      if (span.consecutive) {
        float* target =
            offsets + static_cast<std::size_t>(c) * num_vertices + view.vertices[span.first];
        _mm512_storeu_ps(target, _mm512_add_ps(_mm512_loadu_ps(target), sum));
      } else {
        _mm512_store_ps(offset[c], sum);
      }
    }
    if (span.consecutive) continue;
    scatter_block_offsets(view, span.first, span.count, offset, offsets, num_vertices);
  }
}

#endif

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

bool corrective_path_available(CorrectivePath path) {
  switch (path) {
    case CorrectivePath::kPortable:
      return true;
#if defined(__x86_64__)
    case CorrectivePath::kAvx2F16c:
      return kernels::cpu_features().f16c;  // AVX2 + FMA + F16C, under T2MX_FORCE_ISA's cap
    case CorrectivePath::kAvx512:
      return kernels::cpu_features().avx512f;
#endif
    default:
      return false;
  }
}

CorrectivePath best_corrective_path() {
  static const CorrectivePath best =
      corrective_path_available(CorrectivePath::kAvx512)     ? CorrectivePath::kAvx512
      : corrective_path_available(CorrectivePath::kAvx2F16c) ? CorrectivePath::kAvx2F16c
                                                             : CorrectivePath::kPortable;
  return best;
}

void add_joint_corrective(const JointCorrectiveView& corrective,
                          const float feature[kCorrectiveFeaturesPerJoint], float* offsets,
                          std::uint32_t num_vertices) {
  add_joint_corrective_on(best_corrective_path(), corrective, feature, offsets, num_vertices);
}

void add_joint_corrective_on(CorrectivePath path, const JointCorrectiveView& corrective,
                             const float feature[kCorrectiveFeaturesPerJoint], float* offsets,
                             std::uint32_t num_vertices) {
  const bool fp16 = corrective.values_f16 != nullptr;
  switch (path) {
#if defined(__x86_64__)
    case CorrectivePath::kAvx512:
      if (fp16) {
        corrective_avx512(corrective, corrective.values_f16, feature, offsets, num_vertices);
      } else {
        corrective_avx512(corrective, corrective.values_f32, feature, offsets, num_vertices);
      }
      return;
    case CorrectivePath::kAvx2F16c:
      if (fp16) {
        corrective_avx2(corrective, corrective.values_f16, feature, offsets, num_vertices);
      } else {
        corrective_avx2(corrective, corrective.values_f32, feature, offsets, num_vertices);
      }
      return;
#endif
    default:
      if (fp16) {
        corrective_f16(corrective, feature, offsets, num_vertices);
      } else {
        corrective_f32(corrective, feature, offsets, num_vertices);
      }
  }
}

T2MX_RIG_MULTIVERSION
void add_planar_offsets(const float* __restrict offsets, std::uint32_t num_vertices,
                        float* __restrict vertices) {
  const float* x = offsets;
  const float* y = offsets + num_vertices;
  const float* z = offsets + 2 * std::size_t{num_vertices};
  for (std::uint32_t v = 0; v < num_vertices; ++v) {
    vertices[v * 3 + 0] += x[v];
    vertices[v * 3 + 1] += y[v];
    vertices[v * 3 + 2] += z[v];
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
