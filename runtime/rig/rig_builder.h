// Writing .t2mxrig files: RigSource holds a rig as plain arrays in the file's own layouts
// (schemas/t2mx_rig.fbs), and build_rig_file() serialises it with every big array aligned to
// 64 bytes. Used by the converter (SMPL-X import, stand-in generator), tests and benchmarks.
//
// Host/tool code (target t2mx_rig_builder, not part of the on-device library): it allocates
// freely. build_rig_file() does not check the source; write_rig_file() loads its own output with
// Rig::from_bytes first, so a file on disk has always passed the loader.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/status.h"

namespace t2mx::rig {

struct SparseRowsSource {
  std::vector<std::uint32_t> row_offsets;
  std::vector<std::uint32_t> columns;
  std::vector<float> values;
};

struct BlendShapesSource {
  std::uint32_t num_components = 0;
  std::vector<std::string> component_names;  // empty or num_components
  std::vector<std::uint32_t> vertices;       // support; empty = every vertex
  std::vector<float> deltas;                 // (num_components, support, 3)
};

struct JointCorrectiveSource {
  int joint = 0;                        // 1..54
  std::vector<std::uint32_t> vertices;  // support
  // Planar (3, 9, support): value[c][e][i] at (c * 9 + e) * support + i, fp32; the writer
  // reorders them into the file's blocks of 16 vertices.
  std::vector<float> values;
};

struct RigSource {
  std::string name;
  std::string provenance;
  std::uint32_t num_vertices = 0;
  std::vector<float> template_vertices;  // (V, 3)
  std::vector<std::string> joint_names;  // empty or 55
  BlendShapesSource shape;
  BlendShapesSource expression;
  SparseRowsSource joint_regressor;  // 55 rows x V
  SparseRowsSource skin_weights;     // V rows x 55
  std::vector<JointCorrectiveSource> correctives;
  bool correctives_fp16 = false;  // store the correctives as binary16 (halves their bytes)
  float corrective_drop_threshold = 0.0f;
  std::vector<std::uint32_t> faces;  // (F, 3)
};

// Serialises `source` (unchecked) into a finished buffer with identifier "T2RG".
std::vector<std::uint8_t> build_rig_file(const RigSource& source);

// Builds, verifies with the runtime loader and replaces `path` atomically (temporary + rename,
// platform/atomic_file.h: a reader with the old rig mapped keeps it). Errors: the loader's
// Status for a source that breaks an invariant (nothing is written then), kIoError naming the
// path; on any error an existing `path` is left as it was.
Status write_rig_file(const RigSource& source, const char* path);

// Loads `bytes` (any alignment; copied to an aligned buffer) with Rig::from_bytes and returns
// its status: the self-check write_rig_file() runs.
Status verify_rig_bytes(const std::vector<std::uint8_t>& bytes);

}  // namespace t2mx::rig
