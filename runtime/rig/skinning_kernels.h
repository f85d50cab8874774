// The per-frame arithmetic of the SMPL-X forward pass on caller buffers: blend shapes, pose
// correctives (fp32 or fp16) and linear blend skinning. No allocation, no error paths: the
// Rig has verified every index these loops follow, and RigDriver checks the arguments.
// On x86-64 the hot loops are compiled for AVX-512, AVX2+FMA and baseline, chosen at load
// time by the CPU (GCC target_clones); aarch64 builds use NEON (fp16 through __fp16).
#pragma once

#include <cstdint>

#include "runtime/motion/skeleton.h"
#include "runtime/rig/rig.h"

namespace t2mx::rig {

// vertices[support[i]] += sum_k coefficients[k] * deltas[k][i] for the first `num_coefficients`
// components (<= basis.num_components). Zero coefficients cost nothing.
void add_blend_shapes(const BlendShapeView& basis, const float* coefficients,
                      std::uint32_t num_coefficients, float* vertices);

// The pose feature of one joint: (R - I) in row-major order, SMPL-X's pose_feature entries.
// Returns false when R is exactly the identity (the corrective adds nothing).
bool pose_feature(const float rotation[9], float feature[kCorrectiveFeaturesPerJoint]);

// offsets[c][support[i]] += sum_e value[c][e][i] * feature[e] for one joint's correctives,
// reading its blocked values once, front to back. `offsets` is planar (3, num_vertices): x of
// every vertex, then y, then z, so blocks of consecutive vertices add as whole SIMD vectors.
// Runs the fastest path this CPU has (best_corrective_path()).
void add_joint_corrective(const JointCorrectiveView& corrective,
                          const float feature[kCorrectiveFeaturesPerJoint], float* offsets,
                          std::uint32_t num_vertices);

// The implementations of add_joint_corrective: the portable loops (the reference, also what
// aarch64 runs, with NEON) and x86 intrinsics. Exposed so tests hold every path to the portable
// one and benchmarks can compare them.
enum class CorrectivePath { kPortable, kAvx2F16c, kAvx512 };
bool corrective_path_available(CorrectivePath path);
CorrectivePath best_corrective_path();
// `path` must be available (corrective_path_available).
void add_joint_corrective_on(CorrectivePath path, const JointCorrectiveView& corrective,
                             const float feature[kCorrectiveFeaturesPerJoint], float* offsets,
                             std::uint32_t num_vertices);
// vertices[v][c] += offsets[c][v] (planar offsets into the (V, 3) mesh).
void add_planar_offsets(const float* offsets, std::uint32_t num_vertices, float* vertices);

// out[v] = (sum_j w_vj A_j) [rest[v]; 1] for every vertex: `transforms` are the 55 row-major
// 4x4 skinning transforms (motion::skinning_transforms), weights the rig's CSR skin weights.
void linear_blend_skinning(const SparseRowsView& weights,
                           const float transforms[motion::kNumJoints][16], const float* rest,
                           std::uint32_t num_vertices, float* out);

}  // namespace t2mx::rig
