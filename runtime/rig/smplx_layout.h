// SMPL-X's dense array layouts (as in SMPLX_NEUTRAL.npz) turned into the sparse layouts of a
// .t2mxrig: CSR matrices for the joint regressor and skin weights, component-major blend shapes
// over their support, and per-joint planar pose correctives. Used by `t2mx-convert rig`, the
// tests and the benchmarks. Host code (part of t2mx_rig_builder); allocates.
#pragma once

#include <cstdint>
#include <vector>

#include "runtime/rig/rig_builder.h"

namespace t2mx::rig {

// A (rows, columns) row-major dense matrix as CSR, keeping entries with |value| > drop
// (drop = 0 keeps every non-zero entry: lossless).
SparseRowsSource sparse_rows_from_dense(const float* dense, std::uint32_t rows,
                                        std::uint32_t columns, float drop = 0.0f);

// Components [first, first + count) of SMPL-X's shapedirs (num_vertices, 3, total_components),
// component-major. The support keeps only vertices some component moves (exactly non-zero),
// or every vertex (empty support list) when that is at least 90 % of them.
BlendShapesSource blend_shapes_from_smplx(const float* shapedirs, std::uint32_t num_vertices,
                                          std::uint32_t total_components, std::uint32_t first,
                                          std::uint32_t count);

// SMPL-X's posedirs (num_vertices, 3, 486) as per-joint correctives: for each joint 1..54 the
// vertices whose 27 values have a largest magnitude > drop_threshold (0: every non-zero
// block, lossless), values planar (3, 9, support). Joints with no such vertex are left out.
std::vector<JointCorrectiveSource> correctives_from_posedirs(const float* posedirs,
                                                             std::uint32_t num_vertices,
                                                             float drop_threshold = 0.0f);

}  // namespace t2mx::rig
